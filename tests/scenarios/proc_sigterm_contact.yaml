description: "Processes: SIGTERM to ius-control with the probe in contact runs the category-1 stop before it exits 0; the plant ends with the brakes on (issue 10 item 4)."
mode: processes
issue10: [4]
duration_s: 7
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, command: "contact -0.004", reply: "ok contact"}
  - {at: 4.0, fault: sigterm_control}
expect:
  control_exit: 0
  control_exit_within_s: 30
  control_stderr_contains: ["category-1 stop done, torque off"]
  control_stdout_contains: ["safety_event operator_stop", "safety_state stop1"]
  sim_brakes: 1
