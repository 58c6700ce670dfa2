#pragma once
// Intrinsics of the depth camera (colour is registered to depth), OpenCV optical frame: x right,
// y down, z forward. Pinhole plus OpenCV's 5-parameter distortion (k1, k2, p1, p2, k3):
//   normalised (x, y) -> r2 = x^2 + y^2, radial = 1 + k1 r2 + k2 r2^2 + k3 r2^3,
//   xd = x radial + 2 p1 x y + p2 (r2 + 2 x^2), yd = y radial + p1 (r2 + 2 y^2) + 2 p2 x y,
//   u = fx xd + cx, v = fy yd + cy.
// project() applies it; ray()/backProject() invert it (fixed-point iteration, as OpenCV's
// undistortPoints), so corners and depth pixels are back-projected along their true rays.
#include <array>

#include <Eigen/Core>

#include "board/board.hpp"

namespace ius::perception {

struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 386.0, fy = 386.0, cx = 321.0, cy = 251.0;
  std::array<double, 5> distortion{0, 0, 0, 0, 0};  // k1, k2, p1, p2, k3

  bool distorted() const {
    for (double d : distortion)
      if (d != 0.0) return true;
    return false;
  }
  // Distorted normalised coordinates of an ideal normalised point.
  Eigen::Vector2d distort(const Eigen::Vector2d& xy) const {
    const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
    const auto& d = distortion;
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    return {x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
            y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y};
  }
  // The ideal normalised coordinates whose distortion is `xy_distorted`.
  Eigen::Vector2d undistort(const Eigen::Vector2d& xy_distorted) const;

  // The ray through pixel (u, v) with z = 1, so that a hit at parameter t has depth z = t.
  Eigen::Vector3d ray(double u, double v) const {
    const Eigen::Vector2d xy((u - cx) / fx, (v - cy) / fy);
    if (!distorted()) return {xy.x(), xy.y(), 1.0};
    const Eigen::Vector2d ideal = undistort(xy);
    return {ideal.x(), ideal.y(), 1.0};
  }
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    Eigen::Vector2d xy(p.x() / p.z(), p.y() / p.z());
    if (distorted()) xy = distort(xy);
    return {fx * xy.x() + cx, fy * xy.y() + cy};
  }
  Eigen::Vector3d backProject(double u, double v, double z) const { return ray(u, v) * z; }
};

// The intrinsics the board gives; throws std::invalid_argument naming a bad field.
CameraIntrinsics intrinsicsFromBoard(const board::Camera& camera);

}  // namespace ius::perception
