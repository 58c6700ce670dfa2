description: "Processes: a client that never reads its replies and 12 idle connections lock nobody out: status and stop from another client are answered (issue 10 item 14)."
mode: processes
issue10: [14]
duration_s: 6
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: socket_slow_reader, count: 3000, detail: status, reply_contains: ["safety=normal"]}
  - {at: 2.0, fault: socket_idle, count: 12, reply: "ok stop"}
expect:
  status_contains: ["safety=stop1"]
