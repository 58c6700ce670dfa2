description: "Holding, joint 1's encoder jumps by 0.05 rad: the hold pulls the arm toward the false position; the probe speed or joint velocity watch stops it (category 1) within a few cycles."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.5, fault: encoder_jump, joint: 1, value: 0.05}
expect:
  final_safety: stop0  # the jump is a feedback fault: position moved without velocity
  reaction_within_cycles: 2
  probe_end: out_of_tissue_or_braked
  drift_max_mm: 30
