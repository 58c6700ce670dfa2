# The surface query's peers (issue 15): Embree 3 and CGAL are linked into the bench only, never
# into the libraries; FCL is the model's own BVH.
find_package(embree 3 REQUIRED)
find_package(CGAL REQUIRED)
target_sources(ius-bench PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/query_sets.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/embree_point_query.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cgal_aabb_query.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fcl_point_query.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/surface_query_peers_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_surface ius_geometry embree CGAL::CGAL)
# The shipped real cortex (../shared/data next to the project), when this checkout has it.
get_filename_component(IUS_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
if(EXISTS ${IUS_SHARED_DATA_DIR}/cortex_hemisphere.ply)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/surface_query_peers_bench.cpp
    PROPERTIES COMPILE_DEFINITIONS IUS_SHARED_DATA_DIR="${IUS_SHARED_DATA_DIR}")
endif()
