ius_add_library(ius_geometry
  SOURCES triangle_mesh.cpp ply_io.cpp ring_disk.cpp mesh_generators.cpp brain_dome.cpp
          mesh_perturbation.cpp mesh_plausibility.cpp
  PUBLIC_LIBS Eigen3::Eigen)
