#pragma once
// Loop subdivision (Loop 1987; boundary rules of Hoppe et al. 1994): each level splits every
// triangle into four and moves the vertices towards the C2 limit surface, so a coarse scan
// becomes a surface whose normal turns smoothly instead of jumping at every facet edge. It is
// approximating: a convex surface shrinks by about 0.3 x edge^2 x curvature (0.3 mm for 6 mm
// facets on a 4 cm radius), which the controller's d then carries as an offset. Boundary edges, and
// edges in three or more triangles, are creases (cubic B-spline along them); a vertex with other
// than two crease edges stays where it is. Triangles keep their winding. Off the RT path
// (allocates).
#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

// One level: 4x the triangles. `mesh` must be valid (validateMesh).
TriangleMesh loopSubdivide(const TriangleMesh& mesh);

// Mean edge length (m) of a mesh with triangles.
double meanEdgeLength(const TriangleMesh& mesh);

// Subdivides until the mean edge length is at most `max_edge_m` (none if it already is, or if
// max_edge_m <= 0), at most `max_levels` levels, and stops before the triangle count would pass
// `max_triangles`. `levels`, if given, receives the levels applied.
TriangleMesh subdivideToEdgeLength(TriangleMesh mesh, double max_edge_m, int max_levels = 3,
                                   std::size_t max_triangles = 1'000'000, int* levels = nullptr);

}  // namespace ius::geometry
