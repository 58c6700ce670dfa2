description: "In contact the control side's CAN controllers go bus-off for 100 ms: every input stale: category-0 stop, the drives brake."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: can_busoff, for: 0.1}
expect:
  events: [joints_age, ft_age]
  final_safety: stop0
  detect_within_cycles: 5
  reaction_within_cycles: 2
  safe_within_cycles: 2
  probe_end: out_of_tissue_or_braked
