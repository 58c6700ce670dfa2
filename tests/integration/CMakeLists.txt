ius_add_test(test_closed_loop
  SOURCES closed_loop_rig.cpp test_closed_loop.cpp
  LIBS ius_lockstep ius_plant ius_controller ius_safety ius_surface ius_geometry ius_model ius_board
  LABELS integration)
