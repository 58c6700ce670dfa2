ius_add_library(ius_controller
  SOURCES
    controller.cpp
    surface_coordinates.cpp
    task_impedance.cpp
    task_inertia.cpp
    torque_limits.cpp
    jerk_limited_profile.cpp
    setpoint_generator.cpp
  PUBLIC_LIBS ius_model ius_board Eigen3::Eigen)
ius_rt_hot_path(controller.cpp surface_coordinates.cpp task_impedance.cpp task_inertia.cpp torque_limits.cpp)
