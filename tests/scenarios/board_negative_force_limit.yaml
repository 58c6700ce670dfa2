description: "A board with a negative contact limit is refused naming the field and the value."
mode: lockstep
board: {set: {limits.force.contact_limit_n: -3}}
duration_s: 1
expect:
  board_error_contains: ["limits.force.contact_limit_n", "-3"]
