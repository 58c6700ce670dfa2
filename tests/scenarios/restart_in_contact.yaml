description: "In contact, ius-control restarts (new CAN I/O and core): it comes up latched restarted with the drives disabled, never tares in contact, and refuses contact until reset (issue 10 item 13)."
mode: lockstep
issue10: [13]
duration_s: 4.5
timeline:
  - {at: 0.3, command: reset, reply: "ok reset"}
  - {at: 0.4, command: hold, reply: "ok hold"}
  - {at: 0.8, command: "contact -0.004", reply: "ok contact"}
  - {at: 3.0, fault: restart_control}
  - {at: 3.6, command: "contact -0.004", reply: "error contact", reply_contains: ["restarted"], state_unchanged: true}
expect:
  probe_end: out_of_tissue_or_braked
