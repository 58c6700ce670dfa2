description: "In contact, joint 6's encoder jumps by 0.4 rad: the measured probe axis is off the normal by more than 20 deg: category-1 stop."
mode: lockstep
limits: [limits.orientation_max_deg]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: encoder_jump, joint: 6, value: 0.4}
expect:
  final_safety: stop0  # the jump is then caught as a feedback fault (category 0)
  detect_within_cycles: 2
  reaction_within_cycles: 2
  probe_end: out_of_tissue_or_braked
