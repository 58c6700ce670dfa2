target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_rt_jitter.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/cyclictest_histogram.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/bench_control_overruns.cpp)
target_link_libraries(ius-bench PRIVATE ius_runtime ius_orchestrator)
# The overrun bench runs the built processes.
target_compile_definitions(ius-bench PRIVATE IUS_SIM_BIN="$<TARGET_FILE:ius-sim>"
                                             IUS_CONTROL_BIN="$<TARGET_FILE:ius-control>")
add_dependencies(ius-bench ius-sim ius-control)
