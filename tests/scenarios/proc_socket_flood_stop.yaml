description: "Processes: a client floods 5000 hold lines without reading while the probe is in contact; a second client's stop still gets through at once and latches (issue 10 item 14)."
mode: processes
issue10: [14]
duration_s: 6
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.5, fault: socket_flood, count: 5000, reply: "ok stop"}
expect:
  status_contains: ["safety=stop1"]
  control_stdout_contains: ["safety_event operator_stop"]
