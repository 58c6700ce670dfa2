# The surface query's peers (issue 15): Embree 3 and CGAL are linked into the bench only, never
# into the libraries; FCL is the model's own BVH. CGAL's peer is its own library: CGAL's
# -frounding-math must not reach the rest of ius-bench (it changes how our code is compiled).
find_package(embree 3 REQUIRED)
find_package(CGAL REQUIRED)
add_library(ius_bench_cgal_peer STATIC ${CMAKE_CURRENT_SOURCE_DIR}/cgal_aabb_query.cpp)
target_include_directories(ius_bench_cgal_peer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(ius_bench_cgal_peer PRIVATE CGAL::CGAL ius_geometry)
target_sources(ius-bench PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/query_sets.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/embree_point_query.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fcl_point_query.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/surface_query_peers_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_surface ius_geometry embree ius_bench_cgal_peer gmp mpfr)
