ius_add_test(test_runtime
  SOURCES test_spsc_ring.cpp test_ring_logger.cpp test_cycle_statistics.cpp test_cycle_trigger.cpp
          test_command_parser.cpp test_rt_check.cpp test_rtbox_board.cpp
  LIBS ius_runtime ius_board)
# The cyclictest histogram parser of the RT bench, tested on sample output.
target_sources(test_runtime PRIVATE test_cyclictest_histogram.cpp
                                    ${PROJECT_SOURCE_DIR}/tools/bench/runtime/cyclictest_histogram.cpp)
target_include_directories(test_runtime PRIVATE ${PROJECT_SOURCE_DIR}/tools)
# The command socket: replies after the RT result, the stop path, limits, access control.
ius_add_test(test_command_socket
  SOURCES test_command_server.cpp test_command_server_limits.cpp test_command_server_access.cpp
  LIBS ius_runtime)
