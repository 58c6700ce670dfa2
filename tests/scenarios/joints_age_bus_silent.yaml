description: "Holding, both arm buses go silent (the control side neither sends nor receives, @ the drives' ids): every joint stale: joints_age, category-0 stop (torque off at once)."
mode: lockstep
limits: [limits.input_age.joints_s]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: can_silent, detail: "0x000-0x7ff", for: 0.1}
expect:
  events: [joints_age, ft_age]
  final_safety: stop0
  detect_within_cycles: 5
  reaction_within_cycles: 2
  safe_within_cycles: 2
  probe_end: braked
