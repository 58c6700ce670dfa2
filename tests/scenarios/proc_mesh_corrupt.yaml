description: "Processes: ius-sim's published mesh region is scribbled in shared memory (payload changed, version bumped): ius-control rejects it (checksum), keeps its surface and stays normal in contact."
mode: processes
duration_s: 6
timeline:
  - {at: 0.5, command: reset, reply: "ok reset"}
  - {at: 0.6, command: hold, reply: "ok hold"}
  - {at: 1.0, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: mesh_corrupt}
  - {at: 4.0, command: status, reply_contains: ["safety=normal"]}
expect:
  status_contains: ["safety=normal", "torque=on"]
  control_stderr_contains: ["checksum"]
