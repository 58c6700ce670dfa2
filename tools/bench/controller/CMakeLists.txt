target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/control_step_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_control_core ius_controller ius_safety ius_surface ius_geometry ius_model
                                        ius_runtime ius_kdl_reference)
# Issue 14: the closed loop on the real cortex cap beside the dome and the plane.
target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cortex_cap_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_procedure)
target_compile_definitions(ius-bench PRIVATE IUS_CORTEX_DATA_DIR="${CMAKE_SOURCE_DIR}/data/cortex")
