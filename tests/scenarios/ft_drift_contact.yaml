description: "In contact the F/T reading drifts by 2 N/s along z: the warning, then the contact limit fires on the reading before 2 s; the true force never passes the limit."
mode: lockstep
duration_s: 6
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: ft_drift, axis: fz, value: -2}
expect:
  events: [contact_force_warn, contact_force, total_force]
  final_safety: retreat
  reaction_within_cycles: 2
  probe_end: out_of_tissue_or_braked
