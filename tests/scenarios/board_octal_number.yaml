description: "A board with rt_priority 010 (octal 8 to YAML 1.1) is refused naming the field and the value."
mode: lockstep
issue10: [16]
board: {replace: [{from: "rt_priority: 80", to: "rt_priority: 010"}]}
duration_s: 1
expect:
  board_error_contains: ["rt_priority", "010"]
