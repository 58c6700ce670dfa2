#pragma once
// One registered RGB-D frame as a camera source delivers it, with the camera pose the pipeline
// believes (FK times hand-eye; identity when the source does not know it). This is the sensors'
// output type: the drivers produce it and perception consumes it, so it lives here, below both.
//
// colour: registered to depth (same size, same intrinsics), one of
//   CV_8UC3 (BGR), CV_8UC4 (BGRA, alpha ignored) or CV_8UC1 (grey, e.g. an IR stream);
//   may be empty when the source gives depth only.
// depth:  CV_16UC1 in depth_unit_m (0 = no measurement).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace ius::camera {

struct RgbdFrame {
  cv::Mat color;
  cv::Mat depth;
  double depth_unit_m = 0.001;
  double timestamp_s = 0.0;
  Eigen::Isometry3d base_T_camera = Eigen::Isometry3d::Identity();
};

}  // namespace ius::camera
