#include "perception/calib/hand_eye.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace ius::perception {
namespace {

cv::Mat toCvRotation(const Eigen::Matrix3d& R) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = R(r, c);
  return m;
}

cv::Mat toCvVector(const Eigen::Vector3d& t) {
  cv::Mat m(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) m.at<double>(r) = t[r];
  return m;
}

cv::HandEyeCalibrationMethod toCv(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::kTsai:
      return cv::CALIB_HAND_EYE_TSAI;
    case HandEyeMethod::kPark:
      return cv::CALIB_HAND_EYE_PARK;
    case HandEyeMethod::kHoraud:
      return cv::CALIB_HAND_EYE_HORAUD;
    case HandEyeMethod::kAndreff:
      return cv::CALIB_HAND_EYE_ANDREFF;
    case HandEyeMethod::kDaniilidis:
      return cv::CALIB_HAND_EYE_DANIILIDIS;
  }
  return cv::CALIB_HAND_EYE_PARK;
}

double angleDeg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI;
}

}  // namespace

HandEyeResult solveHandEye(const std::vector<HandEyeSample>& samples, HandEyeMethod method,
                           double min_rotation_spread_deg) {
  if (samples.size() < 3) {
    throw std::invalid_argument("hand-eye: needs at least 3 robot poses, got " +
                                std::to_string(samples.size()));
  }
  double spread = 0.0;
  for (size_t i = 0; i < samples.size(); ++i)
    for (size_t j = i + 1; j < samples.size(); ++j)
      spread = std::max(spread, angleDeg(samples[i].base_T_flange.linear().transpose() *
                                         samples[j].base_T_flange.linear()));
  if (spread < min_rotation_spread_deg) {
    throw std::invalid_argument(
        "hand-eye: the flange rotations span only " + std::to_string(spread) + " deg (need " +
        std::to_string(min_rotation_spread_deg) + "): rotate about several axes between poses");
  }
  std::vector<cv::Mat> R_gripper2base, t_gripper2base, R_target2cam, t_target2cam;
  for (const HandEyeSample& s : samples) {
    R_gripper2base.push_back(toCvRotation(s.base_T_flange.linear()));
    t_gripper2base.push_back(toCvVector(s.base_T_flange.translation()));
    R_target2cam.push_back(toCvRotation(s.camera_T_board.linear()));
    t_target2cam.push_back(toCvVector(s.camera_T_board.translation()));
  }
  cv::Mat R, t;
  cv::calibrateHandEye(R_gripper2base, t_gripper2base, R_target2cam, t_target2cam, R, t,
                       toCv(method));
  HandEyeResult result;
  result.samples = static_cast<int>(samples.size());
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) result.flange_T_camera.linear()(r, c) = R.at<double>(r, c);
    result.flange_T_camera.translation()[r] = t.at<double>(r);
  }
  // Re-orthonormalise (the solvers return a rotation up to rounding).
  const Eigen::Quaterniond q(result.flange_T_camera.linear());
  result.flange_T_camera.linear() = q.normalized().toRotationMatrix();

  // Consistency: the board pose each sample implies, about their mean (chordal mean rotation).
  std::vector<Eigen::Isometry3d> boards;
  Eigen::Vector3d mean_t = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_R = Eigen::Matrix3d::Zero();
  for (const HandEyeSample& s : samples) {
    boards.push_back(s.base_T_flange * result.flange_T_camera * s.camera_T_board);
    mean_t += boards.back().translation() / double(samples.size());
    sum_R += boards.back().linear();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum_R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  result.base_T_board.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  result.base_T_board.translation() = mean_t;
  double st = 0.0, sr = 0.0;
  for (const Eigen::Isometry3d& b : boards) {
    const double dt = (b.translation() - mean_t).norm();
    const double dr = angleDeg(result.base_T_board.linear().transpose() * b.linear());
    st += dt * dt;
    sr += dr * dr;
    result.board_translation_max_m = std::max(result.board_translation_max_m, dt);
    result.board_rotation_max_deg = std::max(result.board_rotation_max_deg, dr);
  }
  result.board_translation_rms_m = std::sqrt(st / double(boards.size()));
  result.board_rotation_rms_deg = std::sqrt(sr / double(boards.size()));
  return result;
}

std::string HandEyeResult::report() const {
  std::ostringstream s;
  s.precision(4);
  s << "hand-eye over " << samples << " poses: flange_T_camera xyz ["
    << flange_T_camera.translation().transpose() << "] m, rpy ["
    << rpyFromRotation(flange_T_camera.linear()).transpose() << "] rad\n";
  s << "board pose consistency: translation rms " << board_translation_rms_m * 1e3 << " mm (max "
    << board_translation_max_m * 1e3 << "), rotation rms " << board_rotation_rms_deg << " deg (max "
    << board_rotation_max_deg << ")\n";
  return s.str();
}

Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R) {
  // atan2 forms throughout: asin(-R(2,0)) loses half the digits near pitch = +-90 deg.
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  if (cos_pitch < 1e-10) {
    // Gimbal lock: roll and yaw share one axis; put it all in yaw.
    return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

board::Offset offsetFromIsometry(const Eigen::Isometry3d& flange_T_frame) {
  board::Offset o;
  o.xyz = flange_T_frame.translation();
  o.rpy = rpyFromRotation(flange_T_frame.linear());
  return o;
}

std::string toolFrameYaml(const std::string& frame_name, const Eigen::Isometry3d& flange_T_frame,
                          const std::string& comment) {
  std::ostringstream s;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) s << "# " << line << '\n';
  const board::Offset o = offsetFromIsometry(flange_T_frame);
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "%s: {xyz: [%.6f, %.6f, %.6f], rpy: [%.6f, %.6f, %.6f]}\n",
                frame_name.c_str(), o.xyz.x(), o.xyz.y(), o.xyz.z(), o.rpy.x(), o.rpy.y(),
                o.rpy.z());
  s << buffer;
  return s.str();
}

}  // namespace ius::perception
