#pragma once
// Least-squares plane through points: the centroid and the direction of least variance.
#include <vector>

#include <Eigen/Geometry>

namespace ius::perception {

struct FittedPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // centroid of the points
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit; sign arbitrary
  double rms_m = 0.0;
  double max_abs_m = 0.0;
  double signedDistance(const Eigen::Vector3d& p) const { return normal.dot(p - point); }
};

// Throws std::invalid_argument with fewer than 3 points.
FittedPlane fitPlane(const std::vector<Eigen::Vector3d>& points);

}  // namespace ius::perception
