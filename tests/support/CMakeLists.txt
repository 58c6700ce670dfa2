# Catch2 v2 main, compiled once.
add_library(ius_test_support STATIC catch_main.cpp)
target_link_libraries(ius_test_support PUBLIC Catch2::Catch2 ius_alloc_counter Eigen3::Eigen)
target_include_directories(ius_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

# Heap-allocation counter, linked by the tests and the benches (never by a process).
add_library(ius_alloc_counter STATIC alloc_counter.cpp)
target_include_directories(ius_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
