#pragma once
// Hand-eye calibration (eye in hand): the camera's mount on the flange, flange_T_camera, from
// robot poses base_T_flange_i and the calibration board seen from each, camera_T_board_i. The
// board is fixed in the base frame, so base_T_flange_i X camera_T_board_i is the same for every
// i; cv::calibrateHandEye solves AX = XB over the pose pairs. The result's consistency report is
// the spread of the board pose each sample then implies (a mount error shows up as spread).
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "board/board.hpp"

namespace ius::perception {

struct HandEyeSample {
  Eigen::Isometry3d base_T_flange = Eigen::Isometry3d::Identity();  // FK of the joint reading
  Eigen::Isometry3d camera_T_board = Eigen::Isometry3d::Identity();
};

enum class HandEyeMethod { kTsai, kPark, kHoraud, kAndreff, kDaniilidis };

struct HandEyeResult {
  Eigen::Isometry3d flange_T_camera = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_T_board = Eigen::Isometry3d::Identity();  // the mean implied board pose
  int samples = 0;
  double board_translation_rms_m = 0.0, board_translation_max_m = 0.0;
  double board_rotation_rms_deg = 0.0, board_rotation_max_deg = 0.0;
  std::string report() const;
};

// Throws std::invalid_argument with fewer than 3 samples, or when the flange rotations span
// less than min_rotation_spread_deg (AX = XB is then ill-posed: rotate about several axes).
HandEyeResult solveHandEye(const std::vector<HandEyeSample>& samples,
                           HandEyeMethod method = HandEyeMethod::kPark,
                           double min_rotation_spread_deg = 10.0);

// URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix.
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& rotation);
board::Offset offsetFromIsometry(const Eigen::Isometry3d& flange_T_frame);

// The board.yaml line for a tool frame, e.g.
//   camera: {xyz: [0.075000, 0.000000, 0.045000], rpy: [0.000000, 0.000000, 0.000000]}
// preceded by '#' comment lines with the calibration's figures; paste under robot.frames.
std::string toolFrameYaml(const std::string& frame_name, const Eigen::Isometry3d& flange_T_frame,
                          const std::string& comment = "");

}  // namespace ius::perception
