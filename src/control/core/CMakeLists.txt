# The control core: the work of one RT cycle (commands, surface query, impedance law, safety
# monitor, tare) over an immutable model and preallocated data. ius-control, the closed-loop rig
# and the safety-limit harness all run this one step.
ius_add_library(ius_control_core
  SOURCES control_core.cpp
  PUBLIC_LIBS ius_controller ius_safety ius_surface ius_model ius_ft ius_ipc ius_runtime ius_board)
ius_rt_hot_path(control_core.cpp)
# Move timing for the clients that move the arm through ius-control (off the RT path).
ius_add_library(ius_move_timing SOURCES move_timing.cpp PUBLIC_LIBS ius_safety ius_model ius_board)
