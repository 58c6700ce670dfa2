ius_add_test(test_geometry
  SOURCES test_mesh_validation.cpp test_ply_io.cpp test_generators.cpp test_perturbation.cpp
  LIBS ius_geometry)
ius_add_test(test_mesh_plausibility SOURCES test_mesh_plausibility.cpp LIBS ius_geometry)
# Issue 14: mesh files (STL, OBJ), weld, subdivision and units.
ius_add_test(test_mesh_preparation SOURCES test_mesh_io.cpp test_mesh_preparation.cpp LIBS ius_geometry)
# The real cortex meshes ship in data/cortex (see their README); a test skips with a message when
# a file is missing.
set(IUS_CORTEX_DATA_DIR "${CMAKE_SOURCE_DIR}/data/cortex" CACHE PATH "Directory of cortex_cap.ply and cortex_hemisphere.ply")
target_compile_definitions(test_mesh_preparation PRIVATE IUS_CORTEX_DATA_DIR="${IUS_CORTEX_DATA_DIR}")
if(EXISTS "${IUS_CORTEX_DATA_DIR}/cortex_cap.ply" AND EXISTS "${IUS_CORTEX_DATA_DIR}/cortex_hemisphere.ply")
  target_compile_definitions(test_mesh_plausibility PRIVATE IUS_CORTEX_DATA_DIR="${IUS_CORTEX_DATA_DIR}")
endif()
