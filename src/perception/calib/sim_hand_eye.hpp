#pragma once
// Hand-eye capture on the simulated work cell: the calibration board lies on the table, the arm
// visits camera poses around it (IK on the board's nominal `camera` frame), each view is rendered
// from the TRUE camera pose (FK of the true joints, times the nominal mount, times a known mount
// error) and the board's pose is estimated from the image. The samples pair the board pose with
// the flange pose from the (noisy) joint reading, as a real capture would.
#include <cstdint>
#include <string>
#include <vector>

#include "board/board.hpp"
#include "perception/calib/aruco_grid_board.hpp"
#include "perception/calib/hand_eye.hpp"

namespace ius::perception {

struct HandEyeSimOptions {
  ArucoGridBoard board;
  Eigen::Isometry3d base_T_board = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, 0.0));
  // The true mount is nominal (board.yaml's camera frame) times this error.
  Eigen::Isometry3d mount_error = Eigen::Isometry3d::Identity();
  int poses = 12;
  double distance_min_m = 0.30, distance_max_m = 0.40;
  double tilt_min_deg = 15.0, tilt_max_deg = 35.0;
  double roll_max_deg = 35.0;     // about the optical axis
  double joint_noise_rad = 1e-5;  // 1-sigma on the joint reading used for the flange pose
  std::uint64_t seed = 1;
  int render_threads = 2;
  int marker_supersampling = 4;  // n x n samples per marker pixel (tests use fewer, for speed)
};

struct HandEyeCapture {
  std::vector<HandEyeSample> samples;
  std::vector<std::string> skipped;  // poses IK could not reach or where the board was not found
  Eigen::Isometry3d nominal_flange_T_camera = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d true_flange_T_camera = Eigen::Isometry3d::Identity();
  double mean_reprojection_rms_px = 0.0;
};

// Throws std::invalid_argument if the board has no camera section or no `camera` frame.
HandEyeCapture captureHandEyeSim(const board::Board& board, const HandEyeSimOptions& options);

}  // namespace ius::perception
