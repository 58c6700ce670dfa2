description: "Holding, joint 7's encoder jumps by 2.2 rad (q7 reads 2.985, past its 2.8973 limit): the joint-position watch stops the arm (category 1) within 2 cycles; checked moves cannot drive past it (their targets and braking are planned inside)."
mode: lockstep
limits: [limits.joints.position_max]
duration_s: 3
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "move_joints 0 -0.785 0 -2.356 0 1.571 3.2 5", reply: "error move_joints: q7 = 3.2", state_unchanged: true}
  - {at: 1.0, fault: encoder_jump, joint: 7, value: 2.2}
expect:
  events: [joint_position, joint_feedback]
  final_safety: stop0  # the jump itself is then caught as a feedback fault (category 0)
  detect_within_cycles: 2
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
