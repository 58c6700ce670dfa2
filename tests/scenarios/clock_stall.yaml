description: "In contact, bus time stands still for 200 ms while the control side cycles: no frame moves and no time passes, so nothing ages; no event, contact resumes."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 2.5, fault: clock_stall, for: 0.2}
expect:
  events: []
  final_safety: normal
  min_contact_force_n: 0.2
