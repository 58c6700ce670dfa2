description: "With a 2.5 s mesh age limit and no new mesh, the mesh goes stale during contact: mesh_age, category-1 stop (issue 10 item 7)."
mode: lockstep
limits: [limits.input_age.mesh_s]
issue10: [7]
board: {set: {limits.input_age.mesh_s: 2.5}}
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
expect:
  events: [mesh_age]
  final_safety: stop1
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
