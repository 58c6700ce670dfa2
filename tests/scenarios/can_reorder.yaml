description: "In contact, 10% of frames swapped with the next: no safety event, contact held."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 2.0, fault: can_reorder, value: 0.1}
expect:
  events: []
  final_safety: normal
  min_contact_force_n: 0.3
