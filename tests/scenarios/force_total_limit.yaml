description: "In contact, a 6 N lateral spike on the F/T x axis for 20 ms: the total force passes its 5 N limit (contact force stays low); reflex retreat."
mode: lockstep
limits: [limits.force.total_limit_n]
issue10: [6]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: ft_spike, axis: fx, value: 6, for: 0.02}
expect:
  events: [{kind: total_force, limit: 5}]
  final_safety: retreat
  detect_within_cycles: 2
  safe_within_cycles: 2
  probe_end: out_of_tissue_or_braked
