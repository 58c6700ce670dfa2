description: "Holding, every frame delayed by 6 ms (past the 3 ms joint age): joints_age category-0 stop."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: can_delay, value: 0.006}
expect:
  final_safety: stop0
  detect_within_cycles: 8
  reaction_within_cycles: 2
  safe_within_cycles: 2
  probe_end: braked
