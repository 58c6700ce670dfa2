description: "Processes: SIGINT to ius-control in contact is the same category-1 stop as SIGTERM (issue 10 item 4)."
mode: processes
issue10: [4]
duration_s: 7
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, command: "contact -0.004", reply: "ok contact"}
  - {at: 4.0, fault: sigint_control}
expect:
  control_exit: 0
  control_stdout_contains: ["safety_event operator_stop"]
  sim_brakes: 1
