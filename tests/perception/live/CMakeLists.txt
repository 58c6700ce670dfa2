# Live perception: pose lookup and move timing (unit), and the live scan as processes.
ius_add_test(test_perception_live_timing SOURCES test_state_history.cpp
             LIBS ius_perception_live ius_runtime)

if(TARGET ius-sim AND TARGET ius-control AND TARGET ius-perception)
  ius_add_test(test_perception_live
    SOURCES test_live_perception.cpp
    LIBS ius_orchestrator ius_perception ius_board
    LABELS integration multiprocess)
  target_compile_definitions(test_perception_live PRIVATE
    IUS_SIM_BIN="$<TARGET_FILE:ius-sim>" IUS_CONTROL_BIN="$<TARGET_FILE:ius-control>"
    IUS_PERCEPTION_BIN="$<TARGET_FILE:ius-perception>")
  add_dependencies(test_perception_live ius-sim ius-control ius-perception)
endif()
