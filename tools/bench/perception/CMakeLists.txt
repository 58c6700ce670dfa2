# Perception benches. Open3D is linked here only (the comparison peer), never into the libraries.
# GLOBAL: the imported target is used by ius-bench, which is defined in the parent folder.
find_package(Open3D REQUIRED GLOBAL)
target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/perception_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_perception Open3D::Open3D)
