description: "In contact the F/T reading saturates (200 N added: past the 145 N range): a force-limit event (ft_saturated), never a silent switch-off of force monitoring (issue 10 item 6)."
mode: lockstep
issue10: [6]
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: ft_saturate, axis: fz, value: 200, for: 0.05}
expect:
  events: [ft_saturated]
  final_safety: retreat
  detect_within_cycles: 2
  reaction_within_cycles: 2
  probe_end: out_of_tissue_or_braked
