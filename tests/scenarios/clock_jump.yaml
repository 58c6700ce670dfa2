description: "Holding, the control side's clock leaps 50 ms forward: every input reads 50 ms old: category-0 stop."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: clock_jump, value: 0.05}
expect:
  events: [joints_age, ft_age]
  final_safety: stop0
  detect_within_cycles: 1
  reaction_within_cycles: 2
  safe_within_cycles: 2
  probe_end: braked
