#include "perception/localise/marker_detector.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "perception/core/aruco_dictionary.hpp"

namespace ius::perception {
namespace {

Eigen::Isometry3d poseFrom(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  cv::cv2eigen(r, rotation);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return pose;
}

std::array<Eigen::Vector3d, 4> markerModel(double size_m) {
  const double h = size_m / 2;
  return {Eigen::Vector3d(-h, h, 0), Eigen::Vector3d(h, h, 0), Eigen::Vector3d(h, -h, 0),
          Eigen::Vector3d(-h, -h, 0)};
}

}  // namespace

std::array<Eigen::Vector3d, 4> DetectedMarker::corners(const Eigen::Isometry3d& pose,
                                                       double size_m) const {
  std::array<Eigen::Vector3d, 4> out;
  const auto model = markerModel(size_m);
  for (int k = 0; k < 4; ++k) out[k] = pose * model[k];
  return out;
}

cv::Mat toGrey(const cv::Mat& image) {
  cv::Mat grey;
  switch (image.type()) {
    case CV_8UC1:
      grey = image;
      break;
    case CV_8UC3:
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      break;
    case CV_8UC4:
      cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw std::invalid_argument("frame.color: type " + std::to_string(image.type()) +
                                  " (channels " + std::to_string(image.channels()) +
                                  ") is not CV_8UC1 (grey), CV_8UC3 (BGR) or CV_8UC4 (BGRA)");
  }
  return grey;
}

MarkerDetectorOptions detectorOptionsFromBoard(const board::Markers& markers) {
  MarkerDetectorOptions o;
  o.dictionary = markers.dictionary;
  o.marker_size_m = markers.size_m;
  o.params = markers.detector;
  return o;
}

MarkerDetector::MarkerDetector(CameraIntrinsics intrinsics, MarkerDetectorOptions options)
    : intrinsics_(intrinsics), options_(std::move(options)) {
  arucoDictionary(options_.dictionary);  // validates the name
  if (!(options_.marker_size_m >= 0.0)) {
    throw std::invalid_argument("markers.size_m = " + std::to_string(options_.marker_size_m) +
                                " must be positive");
  }
  const auto& p = options_.params;
  if (p.corner_refinement != "none" && p.corner_refinement != "subpix" &&
      p.corner_refinement != "contour") {
    throw std::invalid_argument("markers.detector.corner_refinement = " + p.corner_refinement +
                                " (expected none, subpix or contour)");
  }
  if (p.adaptive_window_min_px < 3 || p.adaptive_window_max_px < p.adaptive_window_min_px) {
    throw std::invalid_argument(
        "markers.detector.adaptive_window_max_px = " + std::to_string(p.adaptive_window_max_px) +
        " must be >= adaptive_window_min_px (>= 3)");
  }
}

std::vector<DetectedMarker> MarkerDetector::detect(const cv::Mat& image) const {
  const cv::Mat grey = toGrey(image);
  const auto& p = options_.params;
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = p.corner_refinement == "subpix" ? cv::aruco::CORNER_REFINE_SUBPIX
                                   : p.corner_refinement == "contour"
                                       ? cv::aruco::CORNER_REFINE_CONTOUR
                                       : cv::aruco::CORNER_REFINE_NONE;
  params->cornerRefinementWinSize = p.refinement_window_px;
  params->cornerRefinementMinAccuracy = 0.01;
  params->cornerRefinementMaxIterations = 50;
  params->adaptiveThreshWinSizeMin = p.adaptive_window_min_px;
  params->adaptiveThreshWinSizeMax = p.adaptive_window_max_px;
  params->adaptiveThreshWinSizeStep = p.adaptive_window_step_px;
  params->minMarkerPerimeterRate = p.min_marker_perimeter_rate;
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::aruco::detectMarkers(grey, arucoDictionary(options_.dictionary), corners, ids, params);

  const cv::Matx33d K(intrinsics_.fx, 0, intrinsics_.cx, 0, intrinsics_.fy, intrinsics_.cy, 0, 0,
                      1);
  const auto& d = intrinsics_.distortion;
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << d[0], d[1], d[2], d[3], d[4]);
  std::vector<DetectedMarker> out;
  for (size_t m = 0; m < ids.size(); ++m) {
    DetectedMarker dm;
    dm.id = ids[m];
    for (int k = 0; k < 4; ++k) dm.pixels[k] = Eigen::Vector2d(corners[m][k].x, corners[m][k].y);
    for (int k = 0; k < 4; ++k) dm.side_px += (dm.pixels[(k + 1) % 4] - dm.pixels[k]).norm() / 4;
    if (options_.marker_size_m > 0.0) {
      std::vector<cv::Point3f> object;
      for (const auto& c : markerModel(options_.marker_size_m))
        object.emplace_back(float(c.x()), float(c.y()), float(c.z()));
      std::vector<cv::Mat> rvecs, tvecs;
      cv::Mat errors;
      const int solutions =
          cv::solvePnPGeneric(object, corners[m], K, dist, rvecs, tvecs, false,
                              cv::SOLVEPNP_IPPE_SQUARE, cv::noArray(), cv::noArray(), errors);
      if (solutions >= 1) {
        dm.has_pose = true;
        dm.camera_T_marker = poseFrom(rvecs[0], tvecs[0]);
        dm.reprojection_rms_px = errors.at<double>(0);
        dm.alternative = solutions >= 2 ? poseFrom(rvecs[1], tvecs[1]) : dm.camera_T_marker;
        dm.alternative_rms_px = solutions >= 2 ? errors.at<double>(1) : dm.reprojection_rms_px;
        const double sigma_px = std::max(0.1, dm.reprojection_rms_px);
        dm.range_sigma_m = dm.camera_T_marker.translation().norm() * sigma_px / dm.side_px;
      }
    }
    out.push_back(dm);
  }
  return out;
}

}  // namespace ius::perception
