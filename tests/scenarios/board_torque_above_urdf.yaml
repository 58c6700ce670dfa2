description: "A board with joint 1's torque limit 870 Nm against the URDF's 87 Nm is refused naming the field and the value."
mode: lockstep
issue10: [16]
board: {set: {limits.joints.torque_max: [870, 87, 87, 87, 12, 12, 12]}}
duration_s: 1
expect:
  board_error_contains: ["limits.joints.torque_max", "870"]
