ius_add_library(ius_ft
  SOURCES ati_netft_can.cpp
  PUBLIC_LIBS ius_can Eigen3::Eigen)
