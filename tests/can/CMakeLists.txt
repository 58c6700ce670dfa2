ius_add_test(can_tests
  SOURCES frame_timing_test.cpp virtual_bus_test.cpp candump_test.cpp fault_injector_test.cpp
          socketcan_codec_test.cpp recording_port_test.cpp
  LIBS ius_can
  LABELS can)
