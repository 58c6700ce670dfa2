# Issue 13 item 2: chart regions, raster and coverage patterns, the coverage map.
ius_add_test(test_scan_plan
  SOURCES test_chart_region.cpp test_scan_pattern.cpp test_coverage_map.cpp
  LIBS ius_scan_plan ius_board)
