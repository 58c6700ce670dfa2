ius_add_test(test_closed_loop
  SOURCES test_closed_loop.cpp
  LIBS ius_procedure
  LABELS integration)

ius_add_test(test_bus_lockstep
  SOURCES bus_rig.cpp test_bus_lockstep.cpp
  LIBS ius_bus_sim ius_control_app ius_plant ius_board
  LABELS integration)
