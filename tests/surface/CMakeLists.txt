ius_add_test(test_surface
  SOURCES test_surface_chart.cpp test_surface_model.cpp test_surface_slot.cpp test_orientation_field.cpp
          test_closest_point.cpp test_scan_region.cpp
  LIBS ius_surface ius_geometry)
# The real cortex meshes ship in data/cortex (see their README); a test skips with a message when
# a file is missing.
target_compile_definitions(test_surface PRIVATE IUS_CORTEX_DATA_DIR="${CMAKE_SOURCE_DIR}/data/cortex")
