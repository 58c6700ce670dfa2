description: "A board with joint 1's velocity limit 50 rad/s is refused naming the field and the value."
mode: lockstep
issue10: [16]
board: {set: {limits.joints.velocity_max: [50, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]}}
duration_s: 1
expect:
  board_error_contains: ["limits.joints.velocity_max", "50"]
