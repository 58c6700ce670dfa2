ius_add_test(test_geometry
  SOURCES test_mesh_validation.cpp test_ply_io.cpp test_generators.cpp test_perturbation.cpp
  LIBS ius_geometry)
ius_add_test(test_mesh_plausibility SOURCES test_mesh_plausibility.cpp LIBS ius_geometry)
# The real cortex meshes (see their README); the test reading them is built only when present.
set(IUS_CORTEX_DATA_DIR "/work/shared/data" CACHE PATH "Directory of cortex_cap.ply and cortex_hemisphere.ply")
if(EXISTS "${IUS_CORTEX_DATA_DIR}/cortex_cap.ply" AND EXISTS "${IUS_CORTEX_DATA_DIR}/cortex_hemisphere.ply")
  target_compile_definitions(test_mesh_plausibility PRIVATE IUS_CORTEX_DATA_DIR="${IUS_CORTEX_DATA_DIR}")
endif()
