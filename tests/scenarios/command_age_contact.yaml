description: "In contact, the supervising client falls silent: the command age passes 0.5 s: category-1 stop (issue 10 item 7)."
mode: lockstep
limits: [limits.input_age.command_s]
issue10: [7]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: supervisor_silent}
expect:
  events: [command_age]
  final_safety: stop1
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
