description: "In contact, a plausible mesh 8 mm off is published: the swap guard (distance at the probe's real TCP) defers it, the surface stays, no safety event (issue 10 item 8)."
mode: lockstep
issue10: [8]
duration_s: 4
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 2.5, fault: mesh_publish, detail: raised}
  - {at: 0.1, fault: mesh_publish, detail: dome}
expect:
  events: []
  final_safety: normal
  mesh_swapped: 1
  mesh_rejected: 0
  min_contact_force_n: 0.3
