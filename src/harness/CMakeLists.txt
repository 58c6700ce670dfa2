# The safety-limit harness (issue 11): scenario files, their loader, the lockstep runner (bus
# simulator + CanRobotIo + ControlCore in one process) and the process runner (ius-sim and
# ius-control through the orchestrator), measurements and the report. ius-harness
# (tools/harness) is its thin main; tests/harness runs a subset in ctest.
if(NOT TARGET ius_bus_sim OR NOT TARGET ius_orchestrator)
  message(STATUS "ius_harness not built: it needs ius_bus_sim and ius_orchestrator")
  return()
endif()
ius_add_library(ius_harness
  SOURCES scenario_loader.cpp board_variant.cpp harness_rig.cpp mesh_faults.cpp
          lockstep_runner.cpp process_runner.cpp report.cpp harness_run.cpp
  PUBLIC_LIBS ius_bus_sim ius_control_app ius_orchestrator ius_board ius_plant ius_geometry ius_ipc
  PRIVATE_LIBS yaml-cpp rt)
