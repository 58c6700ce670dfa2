#pragma once
// Conversions between the model's Transform and Eigen::Isometry3d.
#include <Eigen/Geometry>

#include "control/model/model.hpp"

namespace ius::perception {

inline Eigen::Isometry3d toIsometry(const model::Transform& t) {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = t.rotation;
  iso.translation() = t.translation;
  return iso;
}

inline model::Transform toTransform(const Eigen::Isometry3d& iso) {
  return {iso.linear(), iso.translation()};
}

// A small rigid perturbation: rotation vector (rad) and translation (m).
inline Eigen::Isometry3d perturbation(const Eigen::Vector3d& rotation_vector,
                                      const Eigen::Vector3d& translation) {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  const double angle = rotation_vector.norm();
  if (angle > 0.0) iso.linear() = Eigen::AngleAxisd(angle, rotation_vector / angle).matrix();
  iso.translation() = translation;
  return iso;
}

}  // namespace ius::perception
