ius_add_test(safety_tests
  SOURCES safety_monitor_test.cpp
  LIBS ius_safety ius_controller_test_surfaces ius_model ius_board)
