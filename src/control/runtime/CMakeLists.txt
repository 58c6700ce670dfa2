find_package(Threads REQUIRED)
ius_add_library(ius_runtime
  SOURCES latency_histogram.cpp cycle_statistics.cpp cycle_trigger.cpp rt_thread.cpp
          ring_logger.cpp command_parser.cpp command_result.cpp command_server.cpp socket_access.cpp
          instance_lock.cpp rt_check.cpp
  PUBLIC_LIBS ius_board Threads::Threads)
