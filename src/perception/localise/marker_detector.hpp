#pragma once
// ArUco marker detection on its own: every marker of the dictionary in an image, with its
// sub-pixel corners and, when the printed size is known, its pose from PnP with the intrinsics
// (distortion included). No depth, no board ids: the caller decides what a marker means.
//
// Input image: CV_8UC1 (grey, e.g. an IR stream), CV_8UC3 (BGR) or CV_8UC4 (BGRA); anything else
// is refused naming the type. Detector parameters (corner refinement, adaptive threshold
// windows, minimum perimeter) come from the board's markers.detector section.
//
// Pose: OpenCV's IPPE_SQUARE gives the two poses of the planar ambiguity; `camera_T_marker` is
// the one with the lower reprojection error and `alternative` the other (a caller with an
// independent normal, e.g. depth, picks between them). Marker frame: origin at the centre, x to
// the TR corner's side, y up (TL above BL), z out of the printed face. range_sigma_m is the
// 1-sigma range uncertainty of the PnP pose: z * corner_sigma / side_px, where corner_sigma is
// the reprojection RMS floored at 0.1 px (the range comes from the marker's apparent size).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "board/board.hpp"
#include "perception/core/camera_intrinsics.hpp"

namespace ius::perception {

struct MarkerDetectorOptions {
  std::string dictionary = "DICT_4X4_50";
  double marker_size_m = 0.0;  // 0: corners only, no pose
  board::MarkerDetector params;
};

struct DetectedMarker {
  int id = 0;
  std::array<Eigen::Vector2d, 4> pixels;  // OpenCV order TL, TR, BR, BL (distorted image)
  double side_px = 0.0;                   // mean side length in the image
  bool has_pose = false;
  Eigen::Isometry3d camera_T_marker = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d alternative = Eigen::Isometry3d::Identity();
  double reprojection_rms_px = 0.0;
  double alternative_rms_px = 0.0;
  double range_sigma_m = 0.0;
  // The marker's corners in the camera frame for a pose (OpenCV order).
  std::array<Eigen::Vector3d, 4> corners(const Eigen::Isometry3d& pose, double size_m) const;
};

// Grey copy of a CV_8UC1/3/4 image; throws std::invalid_argument naming the type otherwise.
cv::Mat toGrey(const cv::Mat& image);

class MarkerDetector {
 public:
  // Throws std::invalid_argument naming an unknown dictionary or a bad parameter.
  MarkerDetector(CameraIntrinsics intrinsics, MarkerDetectorOptions options);

  // Every marker found, in detection order (a marker printed twice appears twice).
  std::vector<DetectedMarker> detect(const cv::Mat& image) const;

  const MarkerDetectorOptions& options() const { return options_; }

 private:
  CameraIntrinsics intrinsics_;
  MarkerDetectorOptions options_;
};

MarkerDetectorOptions detectorOptionsFromBoard(const board::Markers& markers);

}  // namespace ius::perception
