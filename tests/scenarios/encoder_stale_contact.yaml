description: "In contact, joint 2's TPDOs stop (stale encoder, heartbeat alive): joint_lost within the joint age, category-1 stop."
mode: lockstep
limits: [limits.input_age.joints_s]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: encoder_stale, joint: 2}
expect:
  events: [joint_lost]
  final_safety: stop1
  detect_within_cycles: 5
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
