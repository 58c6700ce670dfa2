#pragma once
// Surfaces with closed-form closest point, chart and exact derivatives, to feed the controller
// SurfacePoints until (and besides) the mesh query.
#include <Eigen/Core>

#include "control/surface/surface_point.hpp"

namespace ius::testing {

// The plane through `origin` with unit normal frame.col(2); chart s = (t1, t2) . (p - origin).
struct AnalyticPlane {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  // columns t1, t2, n
  surface::SurfacePoint query(const Eigen::Vector3d& p) const;
};

// The outside of a sphere; chart s = radius * (n_x, n_y), t1 = e_x projected on the tangent plane.
struct AnalyticSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.1;
  surface::SurfacePoint query(const Eigen::Vector3d& p) const;
};

}  // namespace ius::testing
