ius_add_test(canopen_tests
  SOURCES cia402_test.cpp drive_units_test.cpp master_conformance_test.cpp bus_schedule_test.cpp
  LIBS ius_canopen ius_device_emulators ius_can ius_board
  LABELS canopen)
