description: "Holding, 1% of frames have one data bit flipped: the arm never moves unsafely (stops or holds), the force stays under the limit."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: can_corrupt, value: 0.01}
expect:
  probe_end: out_of_tissue_or_braked
