description: "In contact the F/T bias jumps by 5 N along z (a knock on the sensor): contact limit, retreat within 2 cycles of the detection."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: ft_bias_jump, axis: fz, value: -5}
expect:
  events: [contact_force_warn, contact_force, total_force]
  final_safety: retreat
  detect_within_cycles: 2
  reaction_within_cycles: 2
  probe_end: out_of_tissue_or_braked
