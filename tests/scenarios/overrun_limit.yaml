description: "Holding, 5 consecutive overrun cycles (more than overrun_cycles_max 3): category-0 stop."
mode: lockstep
limits: [limits.overrun_cycles_max]
tags: [smoke]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: overrun, count: 5}
expect:
  events: [overrun]
  final_safety: stop0
  detect_within_cycles: 4
  reaction_within_cycles: 2
  safe_within_cycles: 2
  probe_end: braked
