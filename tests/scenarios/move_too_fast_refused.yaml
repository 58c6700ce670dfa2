description: "A 1 ms and a 1e-300 s move to a far posture, and a target beyond the joint range, are refused before they start naming the joint, the value and the limit (issue 10 item 5)."
mode: lockstep
issue10: [5]
duration_s: 1.5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.6, command: "move_joints 1.5 -0.3 0.5 -1.5 0.5 2.0 0.0 0.001", reply: "error move_joints: q", reply_contains: ["peak"], state_unchanged: true}
  - {at: 0.7, command: "move_joints 1.5 -0.3 0.5 -1.5 0.5 2.0 0.0 1e-300", reply: "error move_joints", state_unchanged: true}
  - {at: 0.8, command: "move_joints 3.5 -0.785 0 -2.356 0 1.571 0.785 5", reply: "error move_joints: q1 = 3.5", state_unchanged: true}
expect:
  events: []
  final_safety: normal
