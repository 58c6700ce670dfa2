# ius-harness: runs the safety-limit scenarios (tests/scenarios) and writes the report.
if(NOT TARGET ius_harness OR NOT TARGET ius-sim OR NOT TARGET ius-control)
  message(STATUS "ius-harness not built: it needs ius_harness, ius-sim and ius-control")
  return()
endif()
add_executable(ius-harness harness_main.cpp)
target_link_libraries(ius-harness PRIVATE ius_harness ius_common)
target_compile_definitions(ius-harness PRIVATE IUS_HARNESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               IUS_HARNESS_SIM_BIN="$<TARGET_FILE:ius-sim>"
                                               IUS_HARNESS_CONTROL_BIN="$<TARGET_FILE:ius-control>")
add_dependencies(ius-harness ius-sim ius-control)
