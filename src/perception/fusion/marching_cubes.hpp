#pragma once
// Iso-surface (tsdf = 0) extraction from a TsdfVolume by marching cubes. The 256-case table is
// derived at start-up rather than typed in: on each cube face (seen from outside, corners
// counter-clockwise) the zero contour runs around every run of positive corners with the positive
// side on its left, with diagonal (ambiguous) faces always separating the positive corners. The
// face segments chain into closed loops around the cube, each loop is one polygon, fanned into
// triangles. The face rule depends only on the face's own corner signs, so neighbouring cubes
// agree on every shared face and the surface is crack-free; vertices sit on the interpolated zero
// crossings of the grid edges. Only cubes whose 8 corners were observed (weight >= min_weight)
// produce triangles. Triangles face the positive (free-space) side. Only allocated bricks are
// visited (the volume is sparse). Triangles with an area below minTriangleArea(voxel) are not
// emitted: every emitted triangle passes the control side's validateMesh() area floor.
#include <array>
#include <cstdint>
#include <vector>

#include "perception/core/mesh.hpp"
#include "perception/fusion/tsdf_volume.hpp"

namespace ius::perception {

// Cube corner c is at offset (c & 1, (c >> 1) & 1, (c >> 2) & 1); edge e joins kCubeEdges[e].
inline constexpr std::array<std::array<int, 2>, 12> kCubeEdges = {{{0, 1},
                                                                   {2, 3},
                                                                   {4, 5},
                                                                   {6, 7},
                                                                   {0, 2},
                                                                   {1, 3},
                                                                   {4, 6},
                                                                   {5, 7},
                                                                   {0, 4},
                                                                   {1, 5},
                                                                   {2, 6},
                                                                   {3, 7}}};

// Triangles (as triples of cube edges) for a corner sign mask (bit c set = corner c positive).
const std::vector<std::array<std::int8_t, 3>>& marchingCubesCase(int mask);

// The smallest triangle area (m^2) extractSurface and the cleaning emit at this voxel size.
double minTriangleArea(double voxel_m);

Mesh extractSurface(const TsdfVolume& volume, float min_weight = 1.0f);

}  // namespace ius::perception
