ius_add_test(test_geometry
  SOURCES test_mesh_validation.cpp test_ply_io.cpp test_generators.cpp test_perturbation.cpp
  LIBS ius_geometry)
