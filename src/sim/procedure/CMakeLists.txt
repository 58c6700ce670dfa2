# The simulated procedure: the real control parts closed over the MuJoCo plant in lockstep.
# The closed-loop tests and ius-demo both run it.
ius_add_library(ius_procedure
  SOURCES closed_loop_rig.cpp
  PUBLIC_LIBS ius_lockstep ius_plant ius_controller ius_safety ius_surface ius_geometry ius_model
              ius_board)
target_compile_definitions(ius_procedure PRIVATE IUS_SOURCE_BOARDS_DIR="${IUS_BOARDS_DIR}")
