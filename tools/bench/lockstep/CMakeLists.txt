target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_lockstep_speed.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/bench_sim_period.cpp)
target_link_libraries(ius-bench PRIVATE ius_bus_sim)
target_link_libraries(ius-bench PRIVATE ius_orchestrator)
# The speed bench runs the built processes (the runtime area defines the same paths).
target_compile_definitions(ius-bench PRIVATE IUS_LOCKSTEP_SIM_BIN="$<TARGET_FILE:ius-sim>"
                                             IUS_LOCKSTEP_CONTROL_BIN="$<TARGET_FILE:ius-control>")
add_dependencies(ius-bench ius-sim ius-control)
