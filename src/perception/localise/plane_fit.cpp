#include "perception/localise/plane_fit.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace ius::perception {

FittedPlane fitPlane(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) {
    throw std::invalid_argument("fitPlane: needs at least 3 points, got " +
                                std::to_string(points.size()));
  }
  FittedPlane plane;
  for (const auto& p : points) plane.point += p;
  plane.point /= double(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - plane.point) * (p - plane.point).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  plane.normal = eig.eigenvectors().col(0).normalized();  // eigenvalues ascend
  double sum2 = 0.0;
  for (const auto& p : points) {
    const double d = plane.signedDistance(p);
    sum2 += d * d;
    plane.max_abs_m = std::max(plane.max_abs_m, std::abs(d));
  }
  plane.rms_m = std::sqrt(sum2 / double(points.size()));
  return plane;
}

}  // namespace ius::perception
