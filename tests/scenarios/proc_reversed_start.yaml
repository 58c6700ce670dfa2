description: "Processes: ius-control started before ius-sim waits for the clock (bounded, signals honoured), attaches when ius-sim comes, and is latched restarted until reset (issue 10 item 11)."
mode: processes
issue10: [11]
start_order: reversed
duration_s: 8
timeline:
  - {at: 0.0, command: status, reply_contains: ["state=restarted"]}
  - {at: 0.1, command: hold, reply: "error hold", reply_contains: ["restarted"]}
  - {at: 0.2, command: reset, reply: "ok reset"}
  - {at: 0.3, command: hold, reply: "ok hold"}
expect:
  control_exit: 0
