#pragma once
// A printed ArUco grid board for hand-eye calibration, and its pose from one colour image.
//
// Board frame: origin at the grid's centre, x along the columns, y up the printed page (row 0 at
// the top), z out of the printed face toward the viewer. Marker corners follow OpenCV's order
// TL, TR, BR, BL. The pose is a PnP fit (IPPE for the planar start, then Levenberg-Marquardt) over
// the sub-pixel corners of every detected marker of the board.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "perception/core/camera_intrinsics.hpp"
#include "perception/scene/sim_scene.hpp"

namespace ius::perception {

struct ArucoGridBoard {
  std::string dictionary = "DICT_4X4_50";
  int markers_x = 5;
  int markers_y = 4;
  double marker_size_m = 0.04;
  // The gap between markers; the renderer's white quiet zone needs >= marker_size / 3.
  double separation_m = 0.015;
  int first_id = 0;  // marker (col, row) has id first_id + row * markers_x + col

  int markerCount() const { return markers_x * markers_y; }
  int id(int index) const { return first_id + index; }
  Eigen::Vector3d markerCentre(int index) const;                  // board frame
  std::array<Eigen::Vector3d, 4> markerCorners(int index) const;  // board frame, TL TR BR BL
};

// Throws std::invalid_argument naming the field and value (sizes, counts, ids vs dictionary).
void validateBoard(const ArucoGridBoard& board);

// The board's markers lying in the plane z = 0 of base_T_board, for the simulated scene.
std::vector<MarkerPlacement> placeBoard(const ArucoGridBoard& board,
                                        const Eigen::Isometry3d& base_T_board);

struct BoardPose {
  Eigen::Isometry3d camera_T_board = Eigen::Isometry3d::Identity();
  int markers = 0;                   // board markers detected and used
  double reprojection_rms_px = 0.0;  // of the used corners
  std::string error;                 // non-empty: no pose (says why)
  bool ok() const { return error.empty(); }
};

// Colour image (CV_8UC3 BGR) without distortion (D435 colour is rectified).
BoardPose estimateBoardPose(const cv::Mat& bgr, const CameraIntrinsics& intrinsics,
                            const ArucoGridBoard& board, int min_markers = 4);

}  // namespace ius::perception
