description: "Holding, 100% frame loss for 30 ms: joints stale past 3 ms: category-0 stop."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: can_drop, value: 1.0, for: 0.03}
expect:
  events: [joints_age, ft_age]
  final_safety: stop0
  detect_within_cycles: 5
  reaction_within_cycles: 2
  safe_within_cycles: 2
  probe_end: braked
