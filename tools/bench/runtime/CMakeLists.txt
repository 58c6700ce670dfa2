target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_rt_jitter.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/cyclictest_histogram.cpp)
target_link_libraries(ius-bench PRIVATE ius_runtime)
