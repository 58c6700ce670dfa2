description: "After reset, joint 6 is turned 0.5 rad (probe 29 deg off the normal), then contact is commanded: refused naming the orientation and the value, the state unchanged (issue 10 item 3)."
mode: lockstep
issue10: [3]
duration_s: 10
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.6, command: "move_joints_rel 6 0.5 8.0", reply: "ok move_joints"}
  - {at: 9.0, command: "contact -0.004", reply: "error contact", reply_contains: ["orientation"], state_unchanged: true}
expect:
  events: []
  final_safety: normal
