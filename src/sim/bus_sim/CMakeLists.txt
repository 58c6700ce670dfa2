# The CAN bus simulator: the plant behind CiA 402 drive emulators and an F/T emulator on the
# board's buses, advanced in lockstep on a simulated clock; plus the phantom scene it holds.
ius_add_library(ius_bus_sim
  SOURCES bus_simulator.cpp phantom_scene.cpp
  PUBLIC_LIBS ius_plant ius_device_emulators ius_canopen ius_model ius_surface ius_geometry ius_board
              Eigen3::Eigen)
