description: "A board whose warning level is above its contact limit is refused."
mode: lockstep
board: {set: {limits.force.contact_warn_n: 4.0}}
duration_s: 1
expect:
  board_error_contains: ["contact_warn_n"]
