ius_add_test(ft_tests
  SOURCES ft_driver_test.cpp tool_gravity_test.cpp
  LIBS ius_ft ius_device_emulators ius_can ius_board
  LABELS ft)
