#include "sim/plant/analytic_tissue.hpp"

#include <stdexcept>
#include <string>

namespace ius::sim {

PlaneTissue::PlaneTissue(const Eigen::Vector3d& point, const Eigen::Vector3d& normal)
    : point_(point), normal_(normal) {
  const double norm = normal.norm();
  if (!(norm > 1e-12)) throw std::invalid_argument("PlaneTissue: normal must be non-zero");
  normal_ /= norm;
}

bool PlaneTissue::signedDistance(const Eigen::Vector3d& p, double& distance,
                                 Eigen::Vector3d& normal) {
  distance = normal_.dot(p - point_);
  normal = normal_;
  return true;
}

SphereTissue::SphereTissue(const Eigen::Vector3d& centre, double radius)
    : centre_(centre), radius_(radius) {
  if (!(radius > 0.0)) {
    throw std::invalid_argument("SphereTissue: radius = " + std::to_string(radius) +
                                ": expected > 0");
  }
}

bool SphereTissue::signedDistance(const Eigen::Vector3d& p, double& distance,
                                  Eigen::Vector3d& normal) {
  const Eigen::Vector3d offset = p - centre_;
  const double r = offset.norm();
  if (r < 1e-12) return false;  // the centre: no unique normal
  distance = r - radius_;
  normal = offset / r;
  return true;
}

}  // namespace ius::sim
