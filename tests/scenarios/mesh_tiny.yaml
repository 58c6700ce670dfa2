description: "In contact a mesh (tiny) is published: the ingest rejects it naming the check and the value, the surface in use stays, no safety event."
mode: lockstep
issue10: [10]
duration_s: 3.5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 2.0, fault: mesh_publish, detail: tiny}
expect:
  events: []
  final_safety: normal
  mesh_swapped: 0
  mesh_rejected: 1
  mesh_error_contains: ["plausibility"]
  min_contact_force_n: 0.3
