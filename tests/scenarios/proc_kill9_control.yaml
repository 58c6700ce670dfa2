description: "Processes: kill -9 of ius-control in contact: the drives' own SYNC-loss reaction removes torque and brakes; the plant ends braked, never pressed on with brakes released (issue 10 item 12)."
mode: processes
issue10: [12]
duration_s: 6
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.5, fault: kill9_control}
expect:
  control_exit: 137
  sim_brakes: 1
