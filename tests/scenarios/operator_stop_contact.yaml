description: "In contact, the operator's stop: a latched category-1 stop (damped, torque off, brakes); contact after it is refused until reset; reset brings torque back (issue 10 items 1 and 2)."
mode: lockstep
issue10: [1, 2]
tags: [smoke]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, command: stop, reply: "ok stop"}
  - {at: 3.6, command: "contact -0.004", reply: "error contact", reply_contains: ["latched"], state_unchanged: true}
  - {at: 3.7, command: hold, reply: "error hold", state_unchanged: true}
  - {at: 3.8, command: reset, reply: "ok reset"}
  - {at: 4.0, command: hold, reply: "ok hold"}
expect:
  events: [operator_stop]
  final_safety: normal
  reaction_within_cycles: 2
  safe_within_cycles: 320
  drift_max_mm: 5
