ius_add_library(ius_model
  SOURCES kinematics.cpp dynamics.cpp joint_friction.cpp model_builder.cpp
  PUBLIC_LIBS Eigen3::Eigen ius_board
  PRIVATE_LIBS PkgConfig::URDFDOM)
ius_rt_hot_path(kinematics.cpp dynamics.cpp joint_friction.cpp)
