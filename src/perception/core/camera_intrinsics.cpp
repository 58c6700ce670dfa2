#include "perception/core/camera_intrinsics.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace ius::perception {

CameraIntrinsics intrinsicsFromBoard(const board::Camera& camera) {
  auto require = [](bool ok, const char* field, double value) {
    if (!ok) {
      throw std::invalid_argument(std::string("sensors.camera.") + field + " = " +
                                  std::to_string(value) + " is out of range");
    }
  };
  require(camera.width > 0 && camera.width <= 8192, "width", camera.width);
  require(camera.height > 0 && camera.height <= 8192, "height", camera.height);
  require(camera.fx > 0.0, "fx", camera.fx);
  require(camera.fy > 0.0, "fy", camera.fy);
  require(camera.cx > 0.0 && camera.cx < camera.width, "cx", camera.cx);
  require(camera.cy > 0.0 && camera.cy < camera.height, "cy", camera.cy);
  CameraIntrinsics k;
  k.width = camera.width;
  k.height = camera.height;
  k.fx = camera.fx;
  k.fy = camera.fy;
  k.cx = camera.cx;
  k.cy = camera.cy;
  k.distortion = camera.distortion;
  return k;
}

Eigen::Vector2d CameraIntrinsics::undistort(const Eigen::Vector2d& xy_distorted) const {
  // Fixed point x = (xd - tangential(x)) / radial(x); converges for the distortions lenses have
  // (|k1 r2| well below 1); a Newton polish removes the rest.
  Eigen::Vector2d x = xy_distorted;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x.squaredNorm();
    const auto& d = distortion;
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const Eigen::Vector2d tangential(
        2.0 * d[2] * x.x() * x.y() + d[3] * (r2 + 2.0 * x.x() * x.x()),
        d[2] * (r2 + 2.0 * x.y() * x.y()) + 2.0 * d[3] * x.x() * x.y());
    x = (xy_distorted - tangential) / radial;
  }
  for (int i = 0; i < 2; ++i) {
    const double h = 1e-7;
    const Eigen::Vector2d f = distort(x) - xy_distorted;
    Eigen::Matrix2d jac;
    jac.col(0) =
        (distort(x + Eigen::Vector2d(h, 0)) - distort(x - Eigen::Vector2d(h, 0))) / (2 * h);
    jac.col(1) =
        (distort(x + Eigen::Vector2d(0, h)) - distort(x - Eigen::Vector2d(0, h))) / (2 * h);
    x -= jac.inverse() * f;
  }
  return x;
}

}  // namespace ius::perception
