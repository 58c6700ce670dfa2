description: "In contact the F/T sensor stops answering: the F/T-age watch stops the arm (category 1) and the brakes hold it."
mode: lockstep
limits: [limits.input_age.ft_s]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: ft_silent}
expect:
  events: [ft_age]
  final_safety: stop1
  detect_within_cycles: 8
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
