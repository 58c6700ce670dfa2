#include "perception/localise/marker_plane.hpp"

#include <algorithm>
#include <sstream>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "perception/core/aruco_dictionary.hpp"
#include "perception/localise/plane_fit.hpp"

namespace ius::perception {
namespace {

// Plane (camera frame) fitted to the depth pixels inside the scaled marker quad, with one round
// of 3-sigma outlier rejection.
FittedPlane depthPlane(const RgbdFrame& frame, const CameraIntrinsics& k,
                       const std::array<Eigen::Vector2d, 4>& quad, double scale, int& used) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : quad) c += p / 4.0;
  std::vector<cv::Point> poly;
  for (const auto& p : quad) {
    const Eigen::Vector2d q = c + scale * (p - c);
    poly.emplace_back(int(std::lround(q.x())), int(std::lround(q.y())));
  }
  cv::Mat mask = cv::Mat::zeros(frame.depth.size(), CV_8U);
  cv::fillConvexPoly(mask, poly, cv::Scalar(255));
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (!mask.at<unsigned char>(v, u)) continue;
      const std::uint16_t raw = frame.depth.at<std::uint16_t>(v, u);
      if (raw == 0) continue;
      points.push_back(k.backProject(u, v, raw * frame.depth_unit_m));
    }
  }
  used = static_cast<int>(points.size());
  if (points.size() < 3) return {};
  FittedPlane plane = fitPlane(points);
  std::vector<Eigen::Vector3d> inliers;
  for (const auto& p : points) {
    if (std::abs(plane.signedDistance(p)) <= 3.0 * plane.rms_m + 1e-9) inliers.push_back(p);
  }
  if (inliers.size() >= 3) plane = fitPlane(inliers);
  used = static_cast<int>(inliers.size());
  return plane;
}

}  // namespace

MarkerPlaneOptions markerOptionsFromBoard(const board::Markers& markers) {
  MarkerPlaneOptions o;
  o.dictionary = markers.dictionary;
  o.marker_size_m = markers.size_m;
  o.ids = markers.ids;
  return o;
}

MarkerPlaneLocaliser::MarkerPlaneLocaliser(CameraIntrinsics intrinsics, MarkerPlaneOptions options)
    : intrinsics_(intrinsics), options_(std::move(options)) {
  arucoDictionary(options_.dictionary);  // validates the name
  if (options_.ids.size() < 3) {
    throw std::invalid_argument("markers.ids: needs at least 3 markers, got " +
                                std::to_string(options_.ids.size()));
  }
  if (!(options_.marker_size_m > 0.0)) {
    throw std::invalid_argument("markers.size_m = " + std::to_string(options_.marker_size_m) +
                                " must be positive");
  }
}

PlaneEstimate MarkerPlaneLocaliser::localise(const RgbdFrame& frame) const {
  if (frame.color.empty() || frame.color.type() != CV_8UC3 || frame.depth.type() != CV_16UC1 ||
      frame.color.size() != frame.depth.size()) {
    throw LocalisationError("frame: expected registered CV_8UC3 colour and CV_16UC1 depth");
  }
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  params->cornerRefinementWinSize = 4;
  params->cornerRefinementMinAccuracy = 0.01;
  params->cornerRefinementMaxIterations = 50;
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::Mat gray;
  cv::cvtColor(frame.color, gray, cv::COLOR_BGR2GRAY);
  cv::aruco::detectMarkers(gray, arucoDictionary(options_.dictionary), corners, ids, params);

  PlaneEstimate estimate;
  std::vector<int> missing;
  std::vector<Eigen::Vector3d> all_corners;
  for (int wanted : options_.ids) {
    const auto it = std::find(ids.begin(), ids.end(), wanted);
    if (it == ids.end() || std::count(ids.begin(), ids.end(), wanted) != 1) {
      missing.push_back(wanted);
      continue;
    }
    const auto& c = corners[static_cast<size_t>(it - ids.begin())];
    MarkerObservation obs;
    obs.id = wanted;
    for (int k = 0; k < 4; ++k) obs.pixels[k] = Eigen::Vector2d(c[k].x, c[k].y);
    const FittedPlane local =
        depthPlane(frame, intrinsics_, obs.pixels, options_.depth_region_scale, obs.depth_pixels);
    obs.depth_plane_rms_m = local.rms_m;
    if (obs.depth_pixels < options_.min_depth_pixels) {
      throw LocalisationError("marker " + std::to_string(wanted) + ": only " +
                              std::to_string(obs.depth_pixels) + " valid depth pixels (need " +
                              std::to_string(options_.min_depth_pixels) + ")");
    }
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d ray = intrinsics_.ray(obs.pixels[k].x(), obs.pixels[k].y());
      const double den = local.normal.dot(ray);
      if (std::abs(den) < 1e-9) throw LocalisationError("marker plane is edge-on to the camera");
      const Eigen::Vector3d p_cam = ray * (local.normal.dot(local.point) / den);
      obs.corners[k] = frame.base_T_camera * p_cam;
      obs.centre += obs.corners[k] / 4.0;
      all_corners.push_back(obs.corners[k]);
    }
    for (int k = 0; k < 4; ++k)
      obs.mean_side_m += (obs.corners[(k + 1) % 4] - obs.corners[k]).norm() / 4;
    if (std::abs(obs.mean_side_m - options_.marker_size_m) > options_.max_side_error_m) {
      throw LocalisationError("marker " + std::to_string(wanted) + ": measured side " +
                              std::to_string(obs.mean_side_m * 1e3) + " mm, board says " +
                              std::to_string(options_.marker_size_m * 1e3) + " mm");
    }
    estimate.markers.push_back(obs);
  }
  if (!missing.empty()) {
    std::ostringstream msg;
    msg << "markers not detected (or detected twice):";
    for (int id : missing) msg << ' ' << id;
    msg << " (detected " << ids.size() << " of " << options_.ids.size() << ")";
    throw LocalisationError(msg.str());
  }
  const FittedPlane plane = fitPlane(all_corners);
  estimate.normal = plane.normal;
  if (estimate.normal.dot(frame.base_T_camera.translation() - plane.point) < 0) {
    estimate.normal = -estimate.normal;
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& m : estimate.markers) centre += m.centre / double(estimate.markers.size());
  estimate.centre = centre - estimate.normal.dot(centre - plane.point) * estimate.normal;
  for (const auto& p : all_corners) {
    estimate.corner_residuals_m.push_back(estimate.normal.dot(p - plane.point));
  }
  estimate.rms_residual_m = plane.rms_m;
  estimate.max_residual_m = plane.max_abs_m;
  if (estimate.max_residual_m > options_.max_corner_residual_m) {
    throw LocalisationError("plane residual " + std::to_string(estimate.max_residual_m * 1e3) +
                            " mm exceeds the bound " +
                            std::to_string(options_.max_corner_residual_m * 1e3) + " mm:\n" +
                            estimate.report());
  }
  return estimate;
}

std::string PlaneEstimate::report() const {
  std::ostringstream s;
  s.precision(4);
  s << "plane centre [" << centre.transpose() << "] m, normal [" << normal.transpose() << "]\n";
  s << "corner residuals: rms " << rms_residual_m * 1e3 << " mm, max " << max_residual_m * 1e3
    << " mm\n";
  for (size_t i = 0; i < markers.size(); ++i) {
    s << "  marker " << markers[i].id << ": side " << markers[i].mean_side_m * 1e3
      << " mm, depth plane rms " << markers[i].depth_plane_rms_m * 1e3 << " mm over "
      << markers[i].depth_pixels << " px, residuals";
    for (int k = 0; k < 4; ++k) s << ' ' << corner_residuals_m[i * 4 + k] * 1e3;
    s << " mm\n";
  }
  return s.str();
}

}  // namespace ius::perception
