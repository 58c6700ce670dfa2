description: "A drive whose joint names no URDF joint is refused naming the field and the value."
mode: lockstep
issue10: [16]
board: {set: {drives.0.joint: panda_joint9}}
duration_s: 1
expect:
  board_error_contains: ["drives", "panda_joint9"]
