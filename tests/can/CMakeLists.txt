ius_add_test(can_tests
  SOURCES frame_timing_test.cpp virtual_bus_test.cpp candump_test.cpp fault_injector_test.cpp
          socketcan_codec_test.cpp recording_port_test.cpp
  LIBS ius_can
  LABELS can)

# Issue 13 item 5: the lockstep's futex wait on the shared clock.
ius_add_test(test_shared_clock_wait
  SOURCES shared_clock_wait_test.cpp
  LIBS ius_can
  LABELS can)
