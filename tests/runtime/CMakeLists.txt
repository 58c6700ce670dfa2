ius_add_test(test_runtime
  SOURCES test_spsc_ring.cpp test_ring_logger.cpp test_cycle_statistics.cpp test_cycle_trigger.cpp
          test_command_parser.cpp test_command_server.cpp test_rt_check.cpp test_rtbox_board.cpp
  LIBS ius_runtime ius_board)
