description: "In contact, joint 3's drive faults (overcurrent EMCY): drive_disabled, category-1 stop, brakes; then reset clears it through CiA 402 (issue 10 item 2)."
mode: lockstep
issue10: [2]
duration_s: 6
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: drive_fault, joint: 3}
  - {at: 4.0, command: "contact -0.004", reply: "error contact", reply_contains: ["latched"], state_unchanged: true}
  - {at: 4.2, command: reset, reply: "ok reset"}
  - {at: 4.5, command: hold, reply: "ok hold"}
expect:
  events: [drive_disabled]
  final_safety: normal
  detect_within_cycles: 5
  reaction_within_cycles: 2
