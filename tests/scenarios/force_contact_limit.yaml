description: "Contact driven deep enough that the true force passes a tightened contact limit (1.2 N) - the warning fires first, then the limit's reflex retreat."
mode: lockstep
limits: [limits.force.contact_warn_n, limits.force.contact_limit_n]
tags: [smoke]
board: {set: {limits.force.contact_warn_n: 0.8, limits.force.contact_limit_n: 1.2, ultrasound.contact.force_max_n: 1.0}}
duration_s: 8
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.010", reply: "ok contact"}
expect:
  events: [{kind: contact_force_warn, limit: 0.8}, {kind: contact_force, limit: 1.2}]
  final_safety: retreat
  reaction_within_cycles: 2
  safe_within_cycles: 2
  probe_end: out_of_tissue_or_braked
