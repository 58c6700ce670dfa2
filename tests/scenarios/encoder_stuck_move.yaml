description: "During a joint move, joint 7's encoder sticks: its position no longer follows its reported velocity; the feedback-consistency watch stops the arm (category 0) within two 50-cycle windows."
mode: lockstep
tags: []
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "move_joints_rel 7 0.3 2.0"}
  - {at: 1.2, fault: encoder_stuck, joint: 7}
expect:
  events: [joint_feedback]
  final_safety: stop0
  probe_end: out_of_tissue_or_braked
  detect_within_cycles: 100  # the consistency window is 50 cycles: at most two
  drift_max_mm: 5
