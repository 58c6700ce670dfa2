description: "In contact, a 4 N spike along the F/T z axis for 5 ms: the contact force limit fires on the reading (the true force stays low); retreat within 2 cycles."
mode: lockstep
limits: [limits.force.contact_limit_n]
tags: [smoke]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: ft_spike, axis: fz, value: -4, for: 0.005}
expect:
  events: [contact_force_warn, {kind: contact_force, limit: 3}]
  final_safety: retreat
  detect_within_cycles: 2
  reaction_within_cycles: 2
  probe_end: out_of_tissue_or_braked
