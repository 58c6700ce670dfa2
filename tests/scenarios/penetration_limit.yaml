description: "A plausible mesh 10 mm above the true tissue is swapped in while holding above it (penetration limit 4 mm): the controller's surface says the probe is 5 mm inside; on contact (surface mode) the penetration watch retreats."
mode: lockstep
limits: [limits.penetration_max_m]
issue10: [8]
board: {set: {limits.penetration_max_m: 0.004}}
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.6, fault: mesh_publish, detail: raised, value: 0.010}
  - {at: 1.0, command: "contact -0.003"}
expect:
  events: [penetration]
  final_safety: retreat
  reaction_within_cycles: 2
  mesh_swapped: 1
