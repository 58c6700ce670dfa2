description: "Processes: stop in contact over the socket is a latched category-1 stop: torque off, drives disabled, every motion refused until reset, and reset brings torque back (issue 10 items 1, 2 and 3)."
mode: processes
issue10: [1, 2, 3]
duration_s: 7
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.5, command: stop, reply: "ok stop"}
  - {at: 4.2, command: "contact -0.004", reply: "error contact", reply_contains: ["latched"], state_unchanged: true}
  - {at: 4.3, command: reset, reply: "ok reset"}
  - {at: 4.6, command: hold, reply: "ok hold"}
expect:
  status_contains: ["state=normal", "drives=enabled", "torque=on"]
  control_stdout_contains: ["safety_event operator_stop"]
