description: "In contact a mesh (soup: every triangle with its own vertices) is published: the ingest welds it back into the surface (issue 14 item 3) and swaps it in, no safety event."
mode: lockstep
issue10: [10]
duration_s: 3.5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 2.0, fault: mesh_publish, detail: soup}
expect:
  events: []
  final_safety: normal
  mesh_swapped: 1
  mesh_rejected: 0
  min_contact_force_n: 0.3
