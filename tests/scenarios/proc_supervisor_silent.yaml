description: "Processes: in contact the supervising client's keepalive stops: the command-age watch stops the arm (category 1) (issue 10 item 7)."
mode: processes
issue10: [7]
duration_s: 6
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: stop_keepalive}
expect:
  control_stdout_contains: ["safety_event command_age"]
