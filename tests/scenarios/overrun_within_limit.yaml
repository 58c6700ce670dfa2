description: "Holding, 3 consecutive overruns (not more than overrun_cycles_max): no event."
mode: lockstep
limits: [limits.overrun_cycles_max]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: overrun, count: 3}
expect:
  events: []
  final_safety: normal
