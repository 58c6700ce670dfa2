# The simulated procedure: the control core (ius_control_core, as ius-control runs it) closed
# over the MuJoCo plant in lockstep. The closed-loop tests and ius-demo both run it.
ius_add_library(ius_procedure
  SOURCES closed_loop_rig.cpp plant_robot_io.cpp scan_figures.cpp coarse_scan.cpp
  PUBLIC_LIBS ius_control_core ius_lockstep ius_plant ius_surface ius_geometry ius_board)
target_compile_definitions(ius_procedure PRIVATE IUS_SOURCE_BOARDS_DIR="${IUS_BOARDS_DIR}")
