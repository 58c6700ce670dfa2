target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/can_bus_load_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_canopen ius_device_emulators ius_ft ius_can)
