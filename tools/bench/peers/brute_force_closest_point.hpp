#pragma once
// The reference every closest-point method is checked against before it is timed: the minimum
// over all triangles of the exact point-triangle distance.
#include <Eigen/Core>
#include <limits>

#include "control/surface/closest_point.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ius::bench::peers {

inline double bruteForceDistance(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    const auto hit = surface::closestPointOnTriangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                     mesh.vertices[t[2]]);
    best = std::min(best, (hit.point - p).squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace ius::bench::peers
