description: "A board with q1 max 6.0 rad (the URDF says 2.8973) is refused naming the field and the value."
mode: lockstep
issue10: [16]
board: {set: {limits.joints.position_max: [6.0, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]}}
duration_s: 1
expect:
  board_error_contains: ["limits.joints.position_max", "6"]
