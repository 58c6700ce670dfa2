#pragma once
// Pinhole intrinsics of the depth camera (colour is registered to depth), OpenCV optical frame:
// x right, y down, z forward.
#include <Eigen/Core>

#include "board/board.hpp"

namespace ius::perception {

struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 386.0, fy = 386.0, cx = 321.0, cy = 251.0;

  // The ray through pixel (u, v) with z = 1, so that a hit at parameter t has depth z = t.
  Eigen::Vector3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
  Eigen::Vector3d backProject(double u, double v, double z) const { return ray(u, v) * z; }
};

// The intrinsics the board gives; throws std::invalid_argument naming a bad field.
CameraIntrinsics intrinsicsFromBoard(const board::Camera& camera);

}  // namespace ius::perception
