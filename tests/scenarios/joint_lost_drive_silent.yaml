description: "Holding, joint 4's drive goes silent: joint_lost, category-1 stop on the other joints, the lost drive brakes on its own."
mode: lockstep
limits: [limits.input_age.joints_s]
tags: [smoke]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: drive_silent, joint: 4}
expect:
  events: [joint_lost]
  final_safety: stop1
  detect_within_cycles: 5
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: braked
