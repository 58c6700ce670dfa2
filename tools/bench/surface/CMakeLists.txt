target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/surface_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_surface ius_geometry)
