description: "In contact the F/T sample counter freezes (a stuck sensor repeating its sample): an F/T-age stop (category 1), not force monitoring switched off (issue 10 item 6)."
mode: lockstep
tags: []
limits: [limits.input_age.ft_s]
issue10: [6]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: ft_stale}
expect:
  events: [ft_age]
  final_safety: stop1
  detect_within_cycles: 8
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
