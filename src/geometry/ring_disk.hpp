#pragma once
// A triangulated unit disk of concentric rings (ring i has 6 i vertices), the common layout of
// the plane-like generators (sphere cap, brain dome): triangles are close to equilateral, the
// centre is a vertex, and the triangle count is 6 rings^2.
#include <functional>

#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

// Vertices are (x, y, 0) on the unit disk; ring i lies at radius ring_radius(i / rings), where
// ring_radius maps [0, 1] monotonically onto [0, 1] (identity gives evenly spaced rings).
// Triangles are counter-clockwise seen from +z.
TriangleMesh makeRingDisk(int rings, const std::function<double(double)>& ring_radius);

// Smallest ring count whose disk has at least `triangles` triangles.
int ringsForTriangleCount(int triangles);

}  // namespace ius::geometry
