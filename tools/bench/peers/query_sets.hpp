#pragma once
// The two query sets of the surface-query bench (issue 15), the same for every method:
// - the coherent raster path the RT loop produces (10 um per 1 kHz cycle, at approach heights
//   and pressed into the surface), built from the mesh itself so it works on any surface;
// - random points, uniform in the mesh's bounding box grown by 2 cm (seeded): each a jump, as
//   after a mesh swap.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace ius::bench::peers {

// Raster lines over the middle of the surface (the mesh's xy bounding box shrunk to its central
// 60 %), 7 lines of `samples_per_line` points each; a line's height above the surface is one of
// 20, 15, 10, 5, 0, -1, -2 mm along the nearest vertex normal (found by brute force when the path
// is built, so no method under test shapes it).
std::vector<Eigen::Vector3d> rasterPath(const geometry::TriangleMesh& mesh, int samples_per_line);

std::vector<Eigen::Vector3d> randomPointsInGrownBox(const geometry::TriangleMesh& mesh, int count,
                                                    double margin_m, std::uint64_t seed);

}  // namespace ius::bench::peers
