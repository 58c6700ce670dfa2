description: "The mesh writer restarts (unlinks and recreates its region) and publishes: the ingest reopens the channel and swaps the mesh in (issue 10 item 9)."
mode: lockstep
issue10: [9]
duration_s: 2
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.6, fault: mesh_publish, detail: dome}
  - {at: 1.0, fault: mesh_publish, detail: writer_restart}
expect:
  events: []
  final_safety: normal
  mesh_rejected: 0
  mesh_swapped: 2
