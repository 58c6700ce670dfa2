find_package(fcl 0.7 REQUIRED)
ius_add_library(ius_surface
  SOURCES surface_chart.cpp surface_model.cpp surface_slot.cpp closest_point.cpp
  PUBLIC_LIBS ius_geometry Eigen3::Eigen fcl)
