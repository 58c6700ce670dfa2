ius_add_test(test_surface
  SOURCES test_surface_chart.cpp test_surface_model.cpp test_surface_slot.cpp test_orientation_field.cpp
          test_closest_point.cpp
  LIBS ius_surface ius_geometry)
