description: "In contact, the operator's stop, left latched: the probe ends out of tissue or still with the brakes on, torque off."
mode: lockstep
issue10: [1, 4]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, command: stop, reply: "ok stop"}
expect:
  events: [operator_stop]
  final_safety: stop1
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
  drift_max_mm: 5
