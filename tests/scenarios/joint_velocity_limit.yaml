description: "Joint 1's velocity limit tightened to 0.05 rad/s; an encoder jump in hold makes the arm move faster than that: joint velocity stop (category 1)."
mode: lockstep
limits: [limits.joints.velocity_max]
board: {set: {limits.joints.velocity_max: [0.05, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]}}
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.5, fault: encoder_jump, joint: 1, value: 0.02}
expect:
  final_safety: stop0  # the jump is then caught as a feedback fault (category 0)
  reaction_within_cycles: 2
  probe_end: out_of_tissue_or_braked
