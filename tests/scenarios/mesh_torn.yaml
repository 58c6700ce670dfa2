description: "A mesh slot caught mid-write for 200 ms is retried, never taken; once the write completes the mesh is swapped in."
mode: lockstep
duration_s: 2
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.6, fault: mesh_publish, detail: torn, for: 0.2}
expect:
  events: []
  final_safety: normal
  mesh_rejected: 0
  mesh_swapped: 1
