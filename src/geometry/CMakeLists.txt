ius_add_library(ius_geometry
  SOURCES triangle_mesh.cpp ply_io.cpp ring_disk.cpp mesh_generators.cpp brain_dome.cpp
          mesh_perturbation.cpp mesh_plausibility.cpp mesh_weld.cpp loop_subdivision.cpp mesh_io.cpp
          taubin_smoothing.cpp
  PUBLIC_LIBS Eigen3::Eigen)
