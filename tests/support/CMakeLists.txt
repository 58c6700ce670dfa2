# Catch2 v2 main, compiled once.
add_library(ius_test_support STATIC catch_main.cpp)
target_link_libraries(ius_test_support PUBLIC Catch2::Catch2 ius_alloc_counter Eigen3::Eigen)
target_include_directories(ius_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

# Heap-allocation counter, linked by the tests and the benches (never by a process).
add_library(ius_alloc_counter STATIC alloc_counter.cpp)
target_include_directories(ius_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

# A seccomp filter on one thread: which system calls the RT cycle makes.
add_library(ius_syscall_guard STATIC syscall_guard.cpp)
target_include_directories(ius_syscall_guard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

# KDL (orocos-kdl + kdl_parser) built from the same URDF and board: the reference the model is
# checked and benchmarked against.
# kdl_parser's pkg-config file pulls ROS packages Debian does not ship .pc files for; link directly.
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_library(OROCOS_KDL_LIBRARY orocos-kdl REQUIRED)
add_library(ius_kdl_reference STATIC kdl_reference.cpp)
target_include_directories(ius_kdl_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ius_kdl_reference PUBLIC ius_model ${KDL_PARSER_LIBRARY} ${OROCOS_KDL_LIBRARY})
