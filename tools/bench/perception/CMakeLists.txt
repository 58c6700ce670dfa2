# Perception benches. Open3D is linked here only (the comparison peer), never into the libraries.
# GLOBAL: the imported target is used by ius-bench, which is defined in the parent folder.
find_package(Open3D REQUIRED GLOBAL)
find_package(OpenMP REQUIRED)
find_package(TBB REQUIRED)
target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/perception_bench.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/open3d_tsdf_peers.cpp)
target_link_libraries(ius-bench PRIVATE ius_perception Open3D::Open3D OpenMP::OpenMP_CXX TBB::tbb)
