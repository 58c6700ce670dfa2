description: "With the probe speed limit tightened to 12 mm/s and the setpoint generator allowed 30 mm/s along the surface, an approach 40 mm away drives past it: category-1 stop, brakes."
mode: lockstep
limits: [limits.probe_speed_max_m_s]
board: {set: {limits.probe_speed_max_m_s: 0.012, scan.tangent: {velocity: 0.03, acceleration: 0.1, jerk: 1.0}}}
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "approach 0.04 0 0.01", reply: "ok approach"}
expect:
  events: [probe_speed]
  final_safety: stop1
  reaction_within_cycles: 2
  safe_within_cycles: 320
  probe_end: out_of_tissue_or_braked
