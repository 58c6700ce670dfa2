description: "Holding, a babbling node floods id 0x001 (highest priority) on the control side for 100 ms: the arm stops or holds, never moves unsafely."
mode: lockstep
duration_s: 5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 1.0, fault: can_babble, detail: "0x001", value: 0.0001, for: 0.1}
expect:
  probe_end: out_of_tissue_or_braked
