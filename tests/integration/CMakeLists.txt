ius_add_test(test_closed_loop
  SOURCES test_closed_loop.cpp
  LIBS ius_procedure
  LABELS integration)

ius_add_test(test_bus_lockstep
  SOURCES bus_rig.cpp test_bus_lockstep.cpp
  LIBS ius_harness
  LABELS integration)

# Its own executable: the seccomp-guarded RT thread is parked until the process exits.
ius_add_test(test_rt_cycle_proof
  SOURCES test_rt_cycle_proof.cpp
  LIBS ius_bus_sim ius_control_app ius_plant ius_board ius_syscall_guard
  LABELS integration)

ius_add_test(test_operator_safety_rig
  SOURCES bus_rig.cpp test_operator_safety_rig.cpp
  LIBS ius_harness
  LABELS integration)

# Issue 16 items 2 and 6 in the lockstep rig.
ius_add_test(test_canopen_drives
  SOURCES bus_rig.cpp test_canopen_drives.cpp
  LIBS ius_harness
  LABELS integration)

if(TARGET ius-sim AND TARGET ius-control)
  ius_add_test(test_multiprocess
    SOURCES test_multiprocess.cpp
    LIBS ius_orchestrator
    LABELS integration multiprocess)
  target_compile_definitions(test_multiprocess PRIVATE IUS_SIM_BIN="$<TARGET_FILE:ius-sim>"
                                                       IUS_CONTROL_BIN="$<TARGET_FILE:ius-control>")
  add_dependencies(test_multiprocess ius-sim ius-control)

  ius_add_test(test_operator_safety
    SOURCES test_operator_safety.cpp
    LIBS ius_orchestrator
    LABELS integration multiprocess)
  target_compile_definitions(test_operator_safety PRIVATE IUS_SIM_BIN="$<TARGET_FILE:ius-sim>"
                                                          IUS_CONTROL_BIN="$<TARGET_FILE:ius-control>")
  add_dependencies(test_operator_safety ius-sim ius-control)
endif()

if(TARGET ius-sim AND TARGET ius-control)
  # Issue 10 items 11, 12, 23, 24: ius-sim or ius-control lost (killed, not yet started).
  ius_add_test(test_process_loss
    SOURCES test_process_loss.cpp
    LIBS ius_orchestrator ius_board ius_can
    LABELS integration multiprocess)
  target_compile_definitions(test_process_loss PRIVATE IUS_SIM_BIN="$<TARGET_FILE:ius-sim>"
                                                       IUS_CONTROL_BIN="$<TARGET_FILE:ius-control>")
  add_dependencies(test_process_loss ius-sim ius-control)

  # Issue 16 items 8 and 6: --candump on both processes, NMT pre-operational at the end.
  ius_add_test(test_candump_processes
    SOURCES test_candump_processes.cpp
    LIBS ius_orchestrator ius_board ius_can
    LABELS integration multiprocess)
  target_compile_definitions(test_candump_processes PRIVATE IUS_SIM_BIN="$<TARGET_FILE:ius-sim>"
                                                            IUS_CONTROL_BIN="$<TARGET_FILE:ius-control>")
  add_dependencies(test_candump_processes ius-sim ius-control)
endif()

# Issue 13 item 2: `path` appends in-contact segments in the closed loop.
ius_add_test(test_path_command
  SOURCES test_path_command.cpp
  LIBS ius_procedure ius_scan_plan ius_runtime)

if(TARGET ius-sim AND TARGET ius-control)
  # Issue 13 item 5: ius-sim --gate and the orchestrator's SimGate (deterministic commands).
  ius_add_test(test_sim_gate
    SOURCES test_sim_gate.cpp
    LIBS ius_orchestrator ius_can
    LABELS integration multiprocess)
  target_compile_definitions(test_sim_gate PRIVATE IUS_SIM_BIN="$<TARGET_FILE:ius-sim>"
                                                   IUS_CONTROL_BIN="$<TARGET_FILE:ius-control>")
  add_dependencies(test_sim_gate ius-sim ius-control)
endif()

# Issue 13: `ius run` end to end as processes, with an OpenIGTLink client on loopback.
if(TARGET ius AND TARGET ius-sim AND TARGET ius-control AND TARGET ius-perception)
  ius_add_test(test_ius_run
    SOURCES test_ius_run.cpp
    LIBS ius_run_procedure ius_orchestrator
    LABELS integration multiprocess)
  target_compile_definitions(test_ius_run PRIVATE IUS_RUN_BIN="$<TARGET_FILE:ius>"
                                                  IUS_SIM_BOARD="${PROJECT_SOURCE_DIR}/boards/sim")
  add_dependencies(test_ius_run ius ius-sim ius-control ius-perception)
endif()
