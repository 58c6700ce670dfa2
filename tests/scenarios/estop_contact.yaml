description: "In contact, an E-stop (every drive's power stage off, fault reported): category-1 stop with the brakes on; the probe ends out of tissue or held still."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: estop}
expect:
  events: [drive_disabled]
  final_safety: stop1
  detect_within_cycles: 5
  reaction_within_cycles: 2
  safe_within_cycles: 5
  probe_end: out_of_tissue_or_braked
