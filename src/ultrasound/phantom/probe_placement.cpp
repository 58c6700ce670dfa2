#include "ultrasound/phantom/probe_placement.hpp"

#include <numbers>

namespace ius::ultrasound {

Eigen::Isometry3d probeDown(const Eigen::Vector3d& face, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                  Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  pose.translation() = face;
  return pose;
}

Eigen::Isometry3d probeOnSurface(const Phantom& phantom, double x, double y, double yaw,
                                 double press, double tilt) {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (double dx = -0.006; dx <= 0.0061; dx += 0.002) {
    for (double dy = -0.006; dy <= 0.0061; dy += 0.002) {
      normal += phantom.surfaceNormal(x + dx, y + dy);
    }
  }
  normal.normalize();
  const Eigen::Vector3d surface(x, y, phantom.surfaceHeight(x, y));
  Eigen::Isometry3d pose = probeDown(surface - press * normal, yaw);
  pose.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal).toRotationMatrix() *
      pose.linear() * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY());
  return pose;
}

}  // namespace ius::ultrasound
