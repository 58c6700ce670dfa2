description: "Before reset every motion is refused naming the restarted state, and nothing moves (issue 10 items 3 and 13)."
mode: lockstep
issue10: [3, 13]
duration_s: 1.5
timeline:
  - {at: 0.3, command: hold, reply: "error hold", reply_contains: ["restarted"], state_unchanged: true}
  - {at: 0.4, command: "contact -0.004", reply: "error contact", reply_contains: ["restarted"], state_unchanged: true}
  - {at: 0.5, command: "approach 0 0 0.01", reply: "error approach", reply_contains: ["restarted"], state_unchanged: true}
  - {at: 0.6, command: gravity, reply: "error gravity", reply_contains: ["restarted"], state_unchanged: true}
expect:
  events: []
  final_safety: normal
  probe_end: braked
