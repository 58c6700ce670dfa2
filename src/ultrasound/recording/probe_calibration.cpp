#include "ultrasound/recording/probe_calibration.hpp"

#include <cmath>
#include <sstream>
#include <string>

namespace ius::ultrasound {

Eigen::Isometry3d defaultProbeTImage(int width, double spacing_x_m) {
  if (width <= 0) {
    throw ProbeCalibrationError("probe calibration: width must be positive, got " +
                                std::to_string(width));
  }
  if (!(spacing_x_m > 0.0) || !std::isfinite(spacing_x_m)) {
    throw ProbeCalibrationError("probe calibration: spacing_x_m must be positive, got " +
                                std::to_string(spacing_x_m));
  }
  Eigen::Isometry3d probe_T_image = Eigen::Isometry3d::Identity();
  probe_T_image.linear().col(0) = Eigen::Vector3d::UnitX();
  probe_T_image.linear().col(1) = Eigen::Vector3d::UnitZ();
  probe_T_image.linear().col(2) = -Eigen::Vector3d::UnitY();
  // Pixel centres u * pitch, u = 0..width-1, centred on the face centre.
  probe_T_image.translation() = Eigen::Vector3d(-0.5 * (width - 1) * spacing_x_m, 0.0, 0.0);
  return probe_T_image;
}

void checkProbeTImage(const Eigen::Isometry3d& probe_T_image, std::string_view field) {
  const Eigen::Matrix3d r = probe_T_image.linear();
  const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  std::ostringstream why;
  if (!probe_T_image.matrix().allFinite()) {
    why << "is not finite";
  } else if (orthogonality > 1e-6 || r.determinant() < 0.0) {
    why << "rotation is not a rotation (|R^T R - I| = " << orthogonality
        << ", det = " << r.determinant() << ")";
  } else if (probe_T_image.translation().norm() > 0.2) {
    why << "translation " << probe_T_image.translation().transpose()
        << " m is more than 0.2 m from the probe face";
  } else {
    return;
  }
  throw ProbeCalibrationError("probe calibration: " + std::string(field) + " " + why.str());
}

Eigen::Isometry3d probeTImageFromBoard(const board::UsProbe& probe) {
  Eigen::Isometry3d probe_T_image = Eigen::Isometry3d::Identity();
  probe_T_image.linear() = board::rotationFromRpy(probe.probe_T_image.rpy);
  probe_T_image.translation() = probe.probe_T_image.xyz;
  checkProbeTImage(probe_T_image, "ultrasound.probe.image_to_probe");
  return probe_T_image;
}

}  // namespace ius::ultrasound
