target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/control_step_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_control_core ius_controller ius_safety ius_surface ius_geometry ius_model
                                        ius_runtime ius_kdl_reference)
