ius_add_test(ft_tests
  SOURCES ft_driver_test.cpp
  LIBS ius_ft ius_device_emulators ius_can
  LABELS ft)
