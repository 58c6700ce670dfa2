# The start-up checks every process runs (and prints with --check): board, URDF model, bus load,
# rt_cpu and RT capabilities.
ius_add_library(ius_startup_checks
  SOURCES checks/startup_checks.cpp
  PUBLIC_LIBS ius_runtime ius_board ius_model ius_canopen)

# The process mains. Each links the libraries it wires together.
# ius-control's RT cycle (ControlLoop), its control work (ControlCore: controller, safety,
# setpoints, surface) and its robot I/O over CAN, as a library the integration tests link too.
ius_add_library(ius_control_app
  SOURCES control/control_loop.cpp control/mesh_ingest.cpp
          control/can_robot_io.cpp control/shared_clock_trigger.cpp control/mesh_distance.cpp
          control/surface_swap.cpp control/ft_tare_store.cpp control/telemetry_writer.cpp
  PUBLIC_LIBS ius_control_core ius_runtime ius_ipc ius_board ius_geometry ius_controller ius_safety ius_surface
              ius_model ius_canopen ius_ft ius_can)
add_executable(ius-control control/main.cpp)
target_link_libraries(ius-control PRIVATE ius_control_app ius_common ius_startup_checks)
install(TARGETS ius-control RUNTIME DESTINATION bin COMPONENT runtime)

if(TARGET ius_bus_sim)
  add_executable(ius-sim sim/main.cpp)
  target_link_libraries(ius-sim PRIVATE ius_bus_sim ius_can ius_ipc ius_board ius_common
                                        ius_startup_checks)
  install(TARGETS ius-sim RUNTIME DESTINATION bin COMPONENT runtime)
endif()

# A lab's own surface file onto the mesh channel (issue 14 item 5).
add_subdirectory(mesh_load)
# `ius run`: the procedure end to end (issue 13).
add_subdirectory(run)
