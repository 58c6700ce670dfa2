description: "A board with drives: [] is refused."
mode: lockstep
issue10: [16]
board: {set: {drives: []}}
duration_s: 1
expect:
  board_error_contains: ["drives"]
