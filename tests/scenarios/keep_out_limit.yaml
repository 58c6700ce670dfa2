description: "The keep-out plane raised to 8 mm below the crown (margin 10 mm): contact 4 mm into the dome brings the probe within the margin: category-1 stop."
mode: lockstep
limits: [limits.keep_out_plane]
board: {set: {limits.keep_out_plane: {point: [0, 0, 0.052], normal: [0, 0, 1], margin_m: 0.01}}}
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
expect:
  events: [keep_out]
  final_safety: stop1
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
