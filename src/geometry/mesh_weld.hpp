#pragma once
// Welding: vertices closer than a tolerance become one, so a triangle soup (an unwelded STL, in
// which every triangle has its own three vertices) becomes a connected surface whose edges are
// shared. Triangles that collapse (two corners welded together) and exact duplicates are
// dropped, and unused vertices removed. A vertex joins the first earlier vertex within the
// tolerance (grid hashing with cells of the tolerance), so the result does not depend on the
// order of equal points. Off the RT path.
#include <cstddef>

#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

struct WeldReport {
  std::size_t merged_vertices = 0;      // vertices that joined another one
  std::size_t collapsed_triangles = 0;  // dropped: two corners welded together
  std::size_t duplicate_triangles = 0;  // dropped: the same three vertices as another
  std::size_t unused_vertices = 0;      // removed: in no triangle afterwards
};

// Welds `mesh` in place with `tolerance_m` (> 0; 0 merges only identical points).
WeldReport weldVertices(TriangleMesh& mesh, double tolerance_m);

}  // namespace ius::geometry
