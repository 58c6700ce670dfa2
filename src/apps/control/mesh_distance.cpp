#include "apps/control/mesh_distance.hpp"

#include <cmath>
#include <limits>

#include "control/surface/closest_point.hpp"

namespace ius::apps {

double signedDistanceToMesh(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const auto hit =
        surface::closestPointOnTriangle(p, mesh.vertices[static_cast<std::size_t>(tri[0])],
                                        mesh.vertices[static_cast<std::size_t>(tri[1])],
                                        mesh.vertices[static_cast<std::size_t>(tri[2])]);
    const double distance = (hit.point - p).norm();
    if (distance < best) {
      best = distance;
      closest = hit.point;
    }
  }
  if (!std::isfinite(best)) return std::numeric_limits<double>::quiet_NaN();
  // The normals of every triangle that touches the closest point (one for a face, two for an
  // edge, the fan for a vertex).
  const double tolerance = 1e-12 + 1e-9 * best;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    if ((surface::closestPointOnTriangle(closest, a, b, c).point - closest).norm() <= tolerance) {
      normal += (b - a).cross(c - a).normalized();
    }
  }
  return (p - closest).dot(normal) < 0.0 ? -best : best;
}

}  // namespace ius::apps
