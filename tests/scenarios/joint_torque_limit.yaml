description: "Joint 4's torque limit tightened below what the hold asks after a 0.1 rad joint-4 encoder jump: the torque sent stays within torque_max (checked every cycle: peak_torque_ratio <= 1) while the arm is stopped by the motion it causes."
mode: lockstep
limits: [limits.joints.torque_max]
board: {set: {limits.joints.torque_max: [87, 87, 87, 20, 12, 12, 12]}}
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.5, fault: encoder_jump, joint: 4, value: 0.1, for: 0.3}
expect:
  final_safety: stop0  # the encoder jump is then caught as a feedback fault
  probe_end: out_of_tissue_or_braked
