description: "A 150 s cut of the soak (1% CAN loss, mesh republished every 30 s, a raster every 10 s): no safety fault, the loss counted, RSS growth under 1 MB after a 100 s warm-up (three mesh swaps)."
mode: lockstep
tags: [short_soak]
seed: 11
board:
  # 1% loss on every control-side port: a joint's feedback misses a period with p ~ 0.02 (its
  # SYNC or its TPDO), five in a row ~ 3e-9 per cycle, so 6 ms joint and 8 ms F/T ages hold for
  # 30 minutes at 7 joints (expected trips ~0.04); the 3 ms default would (rightly) stop.
  set: {limits.input_age: {joints_s: 0.006, ft_s: 0.008, command_s: 0.5}}
duration_s: 150
timeline:
  - {at: 0.05, fault: can_drop, value: 0.01}
  - {at: 0.1, fault: mesh_publish, detail: dome}
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 4.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 14.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 24.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 34.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 44.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 54.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 64.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 74.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 84.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 94.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 104.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 114.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 124.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 134.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 144.0, command: "raster -0.005 -0.004 0.01 0.004 0.002 0.005", reply: "ok raster"}
  - {at: 30.0, fault: mesh_publish, detail: dome}
  - {at: 60.0, fault: mesh_publish, detail: dome}
  - {at: 90.0, fault: mesh_publish, detail: dome}
  - {at: 120.0, fault: mesh_publish, detail: dome}
expect:
  events: []
  final_safety: normal
  min_contact_force_n: 0.3
  can_lost_min: 1
  mesh_rejected: 0
  rss_growth_max_kb: 1024
  warmup_s: 100
