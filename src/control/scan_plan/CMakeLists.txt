# Scan patterns and coverage on the surface chart (issue 13 item 2): planning, not RT.
ius_add_library(ius_scan_plan
  SOURCES planar_geometry.cpp chart_region.cpp scan_pattern.cpp coverage_map.cpp
  PUBLIC_LIBS ius_board Eigen3::Eigen)
