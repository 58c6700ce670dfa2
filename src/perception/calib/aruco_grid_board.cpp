#include "perception/calib/aruco_grid_board.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "perception/core/aruco_dictionary.hpp"
#include "perception/localise/marker_detector.hpp"

namespace ius::perception {

Eigen::Vector3d ArucoGridBoard::markerCentre(int index) const {
  const int col = index % markers_x, row = index / markers_x;
  const double pitch = marker_size_m + separation_m;
  return {(col - 0.5 * (markers_x - 1)) * pitch, (0.5 * (markers_y - 1) - row) * pitch, 0.0};
}

std::array<Eigen::Vector3d, 4> ArucoGridBoard::markerCorners(int index) const {
  const Eigen::Vector3d c = markerCentre(index);
  const double h = 0.5 * marker_size_m;
  return {c + Eigen::Vector3d(-h, h, 0), c + Eigen::Vector3d(h, h, 0),
          c + Eigen::Vector3d(h, -h, 0), c + Eigen::Vector3d(-h, -h, 0)};
}

void validateBoard(const ArucoGridBoard& b) {
  const cv::Ptr<cv::aruco::Dictionary> dictionary = arucoDictionary(b.dictionary);
  if (b.markers_x < 1 || b.markers_y < 1 || b.markerCount() < 4) {
    throw std::invalid_argument(
        "calibration board: markers_x x markers_y = " + std::to_string(b.markers_x) + " x " +
        std::to_string(b.markers_y) + " must give at least 4 markers");
  }
  if (!(b.marker_size_m > 0.0 && b.marker_size_m < 1.0)) {
    throw std::invalid_argument("calibration board: marker_size_m = " +
                                std::to_string(b.marker_size_m) + " must be in (0, 1) m");
  }
  if (!(b.separation_m > 0.0)) {
    throw std::invalid_argument("calibration board: separation_m = " +
                                std::to_string(b.separation_m) + " must be positive");
  }
  if (b.first_id < 0 || b.first_id + b.markerCount() > dictionary->bytesList.rows) {
    throw std::invalid_argument("calibration board: ids " + std::to_string(b.first_id) + ".." +
                                std::to_string(b.first_id + b.markerCount() - 1) +
                                " are not all in " + b.dictionary);
  }
}

std::vector<MarkerPlacement> placeBoard(const ArucoGridBoard& board,
                                        const Eigen::Isometry3d& base_T_board) {
  validateBoard(board);
  std::vector<MarkerPlacement> placements;
  for (int i = 0; i < board.markerCount(); ++i) {
    MarkerPlacement m;
    m.id = board.id(i);
    m.centre = base_T_board * board.markerCentre(i);
    m.x_axis = base_T_board.linear().col(0);
    placements.push_back(m);
  }
  return placements;
}

BoardPose estimateBoardPose(const cv::Mat& bgr, const CameraIntrinsics& k,
                            const ArucoGridBoard& board, int min_markers) {
  validateBoard(board);
  BoardPose pose;
  if (bgr.empty() || (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC4 && bgr.type() != CV_8UC1)) {
    pose.error = "image: expected a CV_8UC1 (grey), CV_8UC3 (BGR) or CV_8UC4 (BGRA) image";
    return pose;
  }
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  params->cornerRefinementWinSize = 4;
  params->cornerRefinementMinAccuracy = 0.01;
  params->cornerRefinementMaxIterations = 50;
  const cv::Mat gray = toGrey(bgr);
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::aruco::detectMarkers(gray, arucoDictionary(board.dictionary), corners, ids, params);

  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (size_t d = 0; d < ids.size(); ++d) {
    const int index = ids[d] - board.first_id;
    if (index < 0 || index >= board.markerCount()) continue;
    // A marker id seen twice is a false detection somewhere: use neither.
    if (std::count(ids.begin(), ids.end(), ids[d]) != 1) continue;
    const auto obj = board.markerCorners(index);
    for (int c = 0; c < 4; ++c) {
      object.emplace_back(obj[c].x(), obj[c].y(), obj[c].z());
      image.emplace_back(corners[d][c].x, corners[d][c].y);
    }
    ++pose.markers;
  }
  if (pose.markers < min_markers) {
    pose.error = "board: " + std::to_string(pose.markers) + " of " +
                 std::to_string(board.markerCount()) + " markers detected (need " +
                 std::to_string(min_markers) + ")";
    return pose;
  }
  const cv::Matx33d camera(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Mat no_distortion = cv::Mat::zeros(1, 5, CV_64F);
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(object, image, camera, no_distortion, rvec, tvec, false, cv::SOLVEPNP_IPPE)) {
    pose.error = "board: PnP failed";
    return pose;
  }
  cv::solvePnPRefineLM(object, image, camera, no_distortion, rvec, tvec);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, camera, no_distortion, projected);
  double sum = 0.0;
  for (size_t i = 0; i < image.size(); ++i) {
    const cv::Point2d e = projected[i] - image[i];
    sum += e.dot(e);
  }
  pose.reprojection_rms_px = std::sqrt(sum / double(image.size()));
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.camera_T_board.linear()(r, c) = R(r, c);
    pose.camera_T_board.translation()[r] = tvec.at<double>(r);
  }
  return pose;
}

}  // namespace ius::perception
