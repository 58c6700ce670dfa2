description: "A board with a misspelt limits key is refused naming it."
mode: lockstep
board: {set: {limits.probe_sped_max_m_s: 0.05}}
duration_s: 1
expect:
  board_error_contains: ["probe_sped_max_m_s"]
