find_package(fcl 0.7 REQUIRED)
ius_add_library(ius_surface
  SOURCES board_build_params.cpp scan_region.cpp envelope_surface.cpp surface_chart.cpp tangent_smoothing.cpp orientation_field.cpp surface_model.cpp surface_slot.cpp closest_point.cpp
  PUBLIC_LIBS ius_board ius_geometry Eigen3::Eigen fcl)
ius_rt_hot_path(closest_point.cpp)
