description: "Reset, hold, contact 4 mm into the dome and a short raster; nothing trips and the force stays under the limit."
mode: lockstep
tags: [smoke]
duration_s: 8
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.5, command: "raster -0.005 -0.005 0.01 0.004 0.002 0.005", reply: "ok raster"}
expect:
  events: []
  final_safety: normal
  min_contact_force_n: 0.3
