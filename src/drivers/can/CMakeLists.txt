find_package(Threads REQUIRED)
ius_add_library(ius_can
  SOURCES can_frame.cpp clock.cpp can_port.cpp frame_timing.cpp virtual_bus.cpp candump_log.cpp
          fault_spec.cpp fault_injecting_port.cpp socketcan_codec.cpp socketcan_port.cpp
          shared_clock.cpp recording_port.cpp
  PRIVATE_LIBS rt Threads::Threads)
