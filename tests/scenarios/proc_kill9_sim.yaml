description: "Processes: kill -9 of ius-sim while holding: ius-control notices the lost clock within its bound, reports it and exits non-zero by itself (issue 10 item 11)."
mode: processes
issue10: [11]
duration_s: 30
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.5, fault: kill9_sim}
expect:
  control_exit: 1
  control_exit_within_s: 20
  control_stderr_contains: ["gone or hung"]
