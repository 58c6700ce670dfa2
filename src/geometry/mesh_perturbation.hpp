#pragma once
// Imperfect meshes for robustness tests: measurement noise and holes (occlusions, failed
// reconstruction), as perception will deliver them. Deterministic for a seed.
#include <cstdint>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

// Adds independent Gaussian noise of standard deviation sigma (m) to every vertex coordinate.
TriangleMesh addNoise(const TriangleMesh& mesh, double sigma, std::uint64_t seed);

struct HoleParams {
  int count = 3;         // number of holes
  double radius = 0.01;  // m; triangles whose centroid is within radius of a centre are removed
  // Centres are random vertices whose x and y lie within this fraction of the bounding box's
  // half-extent around its middle, so the holes stay interior rather than notching the rim.
  double interior_fraction = 0.6;
  std::uint64_t seed = 1;
};

// Removes the triangles near `count` random centres and drops vertices no triangle uses.
TriangleMesh punchHoles(const TriangleMesh& mesh, const HoleParams& params);

// The same with explicit hole centres.
TriangleMesh punchHoles(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& centres,
                        double radius);

}  // namespace ius::geometry
