# ius-demo's second part runs the ius-sim and ius-control this build makes (--bin-dir overrides).
if(NOT TARGET ius-sim OR NOT TARGET ius-control)
  message(STATUS "ius-demo not built: it needs the ius-sim and ius-control targets")
  return()
endif()
add_executable(ius-demo demo_main.cpp)
target_link_libraries(ius-demo PRIVATE ius_procedure ius_orchestrator ius_board ius_common)
target_compile_definitions(ius-demo PRIVATE IUS_DEMO_SIM_BIN="$<TARGET_FILE:ius-sim>"
                                            IUS_DEMO_CONTROL_BIN="$<TARGET_FILE:ius-control>")
add_dependencies(ius-demo ius-sim ius-control)
