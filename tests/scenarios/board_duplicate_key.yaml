description: "A board with a duplicate key (the second would silently win) is refused naming the key and both lines."
mode: lockstep
issue10: [16]
board: {replace: [{from: "  probe_speed_max_m_s: 0.05", to: "  probe_speed_max_m_s: 0.05\n  probe_speed_max_m_s: 0.5"}]}
duration_s: 1
expect:
  board_error_contains: ["probe_speed_max_m_s", "duplicate"]
