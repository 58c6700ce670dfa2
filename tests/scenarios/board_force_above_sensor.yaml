description: "A board whose contact limit (300 N) is above the F/T sensor's 145 N range is refused."
mode: lockstep
issue10: [16]
board: {set: {limits.force.contact_limit_n: 300, limits.force.total_limit_n: 400}}
duration_s: 1
expect:
  board_error_contains: ["300"]
