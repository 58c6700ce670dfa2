#pragma once
// Analytic tissue surfaces for tests: an infinite half-space and a ball.
#include "sim/plant/tissue_surface.hpp"

namespace ius::sim {

// Tissue below the plane through `point` with outward `normal` (normalised on construction).
class PlaneTissue final : public TissueSurface {
 public:
  PlaneTissue(const Eigen::Vector3d& point, const Eigen::Vector3d& normal);
  bool signedDistance(const Eigen::Vector3d& p, double& distance, Eigen::Vector3d& normal) override;

 private:
  Eigen::Vector3d point_;
  Eigen::Vector3d normal_;
};

// Tissue inside a ball.
class SphereTissue final : public TissueSurface {
 public:
  SphereTissue(const Eigen::Vector3d& centre, double radius);
  bool signedDistance(const Eigen::Vector3d& p, double& distance, Eigen::Vector3d& normal) override;

 private:
  Eigen::Vector3d centre_;
  double radius_;
};

}  // namespace ius::sim
