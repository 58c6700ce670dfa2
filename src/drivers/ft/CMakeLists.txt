ius_add_library(ius_ft
  SOURCES ati_netft_can.cpp tool_gravity.cpp
  PUBLIC_LIBS ius_can ius_board Eigen3::Eigen)
