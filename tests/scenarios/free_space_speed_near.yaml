description: "Near the tissue the probe-speed limit (0.05 m/s) holds: the arm starts over the phantom's crown, inside limits.free_space's clearance of the tissue box, and the 4.5 s turn of joint 1 that the free-space speed allows away from it is refused against 80 % of 0.05 m/s before it starts."
mode: lockstep
limits: [limits.probe_speed_max_m_s, limits.free_space.clearance_m]
duration_s: 1.5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.5, command: "move_joints_rel 1 0.6 4.5", reply: "error move_joints: probe peak speed",
     reply_contains: ["limit 0.04 m/s"], state_unchanged: true}
expect:
  events: []
  final_safety: normal
