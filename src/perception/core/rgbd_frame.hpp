#pragma once
// One registered RGB-D frame with the camera pose the pipeline believes (FK times hand-eye).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace ius::perception {

struct RgbdFrame {
  cv::Mat color;  // CV_8UC3, BGR
  cv::Mat depth;  // CV_16UC1, in depth units (0 = no measurement)
  double depth_unit_m = 0.001;
  double timestamp_s = 0.0;
  Eigen::Isometry3d base_T_camera = Eigen::Isometry3d::Identity();
};

}  // namespace ius::perception
