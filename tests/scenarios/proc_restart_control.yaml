description: "Processes: ius-control killed in contact and started again: it comes up latched restarted, drives disabled, refusing motion until reset; it does not tare in contact (issue 10 item 13)."
mode: processes
issue10: [13]
duration_s: 9
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.5, fault: kill9_control}
  - {at: 4.0, fault: restart_control}
  - {at: 5.0, command: "contact -0.004", reply: "error contact", reply_contains: ["restarted"]}
  - {at: 5.1, command: status, reply_contains: ["state=restarted", "drives=disabled", "torque=off"]}
expect:
  status_contains: ["state=restarted"]
