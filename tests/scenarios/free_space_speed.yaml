description: "Away from the tissue box the probe may move at the board's free-space speed (limits.free_space, 0.15 m/s). With the box moved 0.5 m behind the robot, joint 1 turned 0.6 rad in 2.8 s (the tip at up to 0.16 m/s planned, 0.8 x 0.15 allowed) is refused, in 4.5 s it is accepted and ends without a trip, and the way back in 2.0 s is refused naming 80 % of the free-space speed."
mode: lockstep
limits: [limits.free_space.probe_speed_max_m_s]
board: {set: {limits.free_space.tissue_box: {min: [-0.7, -0.2, 0.0], max: [-0.5, 0.2, 0.2]}}}
duration_s: 6
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.5, command: "move_joints_rel 1 0.6 2.8", reply: "error move_joints: probe peak speed",
     reply_contains: ["limit 0.12 m/s"], state_unchanged: true}
  - {at: 0.6, command: "move_joints_rel 1 0.6 4.5", reply: "ok move_joints"}
  - {at: 5.5, command: "move_joints_rel 1 -0.6 2.0", reply: "error move_joints: probe peak speed",
     reply_contains: ["limit 0.12 m/s"], state_unchanged: true}
expect:
  events: []
  final_safety: normal
