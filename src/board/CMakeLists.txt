ius_add_library(ius_board
  SOURCES board_loader.cpp board_robot.cpp board_control.cpp board_limits.cpp board_buses.cpp
          board_scan.cpp board_sensors.cpp board_plant.cpp board_ultrasound.cpp board_urdf.cpp yaml_field.cpp
          urdf_chain.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS yaml-cpp PkgConfig::URDFDOM)
