description: "The workspace's top lowered to 5 mm above the probe's start; an approach 20 mm above the surface leaves it: category-1 stop."
mode: lockstep
limits: [limits.workspace]
board: {set: {limits.workspace: {min: [-0.2, -0.8, 0.0], max: [1.0, 0.8, 0.070]}}}
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "approach 0 0 0.02", reply: "ok approach"}
expect:
  events: [workspace]
  final_safety: stop1
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
