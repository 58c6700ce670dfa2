target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_robot_model.cpp)
target_link_libraries(ius-bench PRIVATE ius_model ius_kdl_reference)
