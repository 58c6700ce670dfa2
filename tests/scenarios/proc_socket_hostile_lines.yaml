description: "Processes: malformed and out-of-range lines on the command socket are each refused naming the command (and the field and value), and the state stays as it was."
mode: processes
duration_s: 4
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: socket_malformed}
  - {at: 1.5, fault: socket_out_of_range}
expect:
  status_contains: ["safety=normal", "torque=on"]
