#include "perception/localise/marker_plane.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>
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

// Plane through weighted points (weights 1/sigma^2): weighted centroid, least weighted variance.
FittedPlane weightedPlane(const std::vector<Eigen::Vector3d>& points,
                          const std::vector<double>& weights) {
  double total = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    centroid += weights[i] * points[i];
    total += weights[i];
  }
  centroid /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = points[i] - centroid;
    cov += weights[i] * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  FittedPlane plane;
  plane.point = centroid;
  plane.normal = eig.eigenvectors().col(0).normalized();
  double sum2 = 0.0;
  for (const auto& p : points) {
    const double r = plane.signedDistance(p);
    sum2 += r * r;
    plane.max_abs_m = std::max(plane.max_abs_m, std::abs(r));
  }
  plane.rms_m = std::sqrt(sum2 / double(points.size()));
  return plane;
}

std::string idList(const std::vector<int>& ids) {
  std::ostringstream s;
  for (size_t i = 0; i < ids.size(); ++i) s << (i ? " " : "") << ids[i];
  return s.str();
}

}  // namespace

MarkerPlaneOptions markerOptionsFromBoard(const board::Markers& markers) {
  MarkerPlaneOptions o;
  o.dictionary = markers.dictionary;
  o.marker_size_m = markers.size_m;
  o.ids = markers.ids;
  o.detector = markers.detector;
  o.max_corner_residual_m = markers.detector.max_corner_residual_m;
  o.min_depth_pixels = markers.detector.min_depth_pixels;
  return o;
}

namespace {
MarkerDetectorOptions detectorOptions(const MarkerPlaneOptions& o) {
  MarkerDetectorOptions d;
  d.dictionary = o.dictionary;
  d.marker_size_m = o.marker_size_m;
  d.params = o.detector;
  return d;
}
}  // namespace

MarkerPlaneLocaliser::MarkerPlaneLocaliser(CameraIntrinsics intrinsics, MarkerPlaneOptions options)
    : intrinsics_(intrinsics),
      options_(std::move(options)),
      detector_(intrinsics_, detectorOptions(options_)) {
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
  if (frame.color.empty()) throw LocalisationError("frame: no colour (or IR) image");
  return localise(frame, detector_.detect(frame.color));
}

PlaneEstimate MarkerPlaneLocaliser::localise(const RgbdFrame& frame,
                                             const std::vector<DetectedMarker>& found) const {
  if (frame.depth.type() != CV_16UC1 || frame.depth.cols != intrinsics_.width ||
      frame.depth.rows != intrinsics_.height ||
      (!frame.color.empty() && frame.color.size() != frame.depth.size())) {
    throw LocalisationError(
        "frame: expected CV_16UC1 depth of the intrinsics' size, colour registered to it");
  }
  PlaneEstimate estimate;
  // Sort the detections: board markers seen once, duplicates, ids the board does not name.
  std::vector<const DetectedMarker*> usable;
  for (const DetectedMarker& d : found) {
    if (std::find(options_.ids.begin(), options_.ids.end(), d.id) == options_.ids.end()) {
      if (std::find(estimate.ignored_ids.begin(), estimate.ignored_ids.end(), d.id) ==
          estimate.ignored_ids.end())
        estimate.ignored_ids.push_back(d.id);
    }
  }
  for (int wanted : options_.ids) {
    std::vector<const DetectedMarker*> copies;
    for (const DetectedMarker& d : found)
      if (d.id == wanted) copies.push_back(&d);
    if (copies.empty()) estimate.missing_ids.push_back(wanted);
    if (copies.size() > 1) estimate.duplicate_ids.push_back(wanted);
    if (copies.size() == 1) usable.push_back(copies.front());
  }
  if (usable.size() < 3) {
    std::ostringstream msg;
    msg << "markers: " << usable.size() << " of the board's " << options_.ids.size()
        << " markers usable (need 3)";
    if (!estimate.missing_ids.empty())
      msg << "; not detected: " << idList(estimate.missing_ids) << " ";
    if (!estimate.duplicate_ids.empty())
      msg << "; detected more than once: " << idList(estimate.duplicate_ids) << " ";
    if (!estimate.ignored_ids.empty())
      msg << "; ignored ids not on the board: " << idList(estimate.ignored_ids);
    throw LocalisationError(msg.str());
  }

  // Depth planes under each marker; the camera-frame normal they agree on picks PnP poses.
  std::vector<FittedPlane> local(usable.size());
  std::vector<int> depth_pixels(usable.size(), 0);
  Eigen::Vector3d depth_normal = Eigen::Vector3d::Zero();
  for (size_t m = 0; m < usable.size(); ++m) {
    local[m] = depthPlane(frame, intrinsics_, usable[m]->pixels, options_.depth_region_scale,
                          depth_pixels[m]);
    if (depth_pixels[m] >= options_.min_depth_pixels) {
      Eigen::Vector3d n = local[m].normal;
      if (n.dot(local[m].point) > 0) n = -n;  // toward the camera
      depth_normal += n;
    }
  }

  std::vector<Eigen::Vector3d> all_corners;
  std::vector<double> weights;
  for (size_t m = 0; m < usable.size(); ++m) {
    const DetectedMarker& d = *usable[m];
    MarkerObservation obs;
    obs.id = d.id;
    obs.pixels = d.pixels;
    obs.depth_pixels = depth_pixels[m];
    obs.depth_plane_rms_m = local[m].rms_m;
    if (depth_pixels[m] >= options_.min_depth_pixels) {
      obs.source = CornerSource::kDepth;
      obs.corner_sigma_m = std::max(1e-5, local[m].rms_m / std::sqrt(double(depth_pixels[m])));
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d ray = intrinsics_.ray(d.pixels[k].x(), d.pixels[k].y());
        const double den = local[m].normal.dot(ray);
        if (std::abs(den) < 1e-9) throw LocalisationError("marker plane is edge-on to the camera");
        obs.corners[k] = frame.base_T_camera * (ray * (local[m].normal.dot(local[m].point) / den));
      }
    } else {
      if (!d.has_pose) {
        throw LocalisationError("marker " + std::to_string(d.id) + ": only " +
                                std::to_string(depth_pixels[m]) +
                                " valid depth pixels and no PnP pose");
      }
      obs.source = CornerSource::kPnp;
      obs.corner_sigma_m = d.range_sigma_m;
      Eigen::Isometry3d pose = d.camera_T_marker;
      if (depth_normal.norm() > 0 &&
          d.alternative.linear().col(2).dot(depth_normal) > pose.linear().col(2).dot(depth_normal))
        pose = d.alternative;
      const auto cam = d.corners(pose, options_.marker_size_m);
      for (int k = 0; k < 4; ++k) obs.corners[k] = frame.base_T_camera * cam[k];
    }
    for (int k = 0; k < 4; ++k) {
      obs.centre += obs.corners[k] / 4.0;
      all_corners.push_back(obs.corners[k]);
      weights.push_back(1.0 / (obs.corner_sigma_m * obs.corner_sigma_m));
    }
    for (int k = 0; k < 4; ++k)
      obs.mean_side_m += (obs.corners[(k + 1) % 4] - obs.corners[k]).norm() / 4;
    if (obs.source == CornerSource::kDepth &&
        std::abs(obs.mean_side_m - options_.marker_size_m) > options_.max_side_error_m) {
      throw LocalisationError("marker " + std::to_string(d.id) + ": measured side " +
                              std::to_string(obs.mean_side_m * 1e3) + " mm, board says " +
                              std::to_string(options_.marker_size_m * 1e3) + " mm");
    }
    estimate.markers.push_back(obs);
  }

  const FittedPlane plane = weightedPlane(all_corners, weights);
  estimate.normal = plane.normal;
  if (estimate.normal.dot(frame.base_T_camera.translation() - plane.point) < 0) {
    estimate.normal = -estimate.normal;
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& m : estimate.markers) centre += m.centre / double(estimate.markers.size());
  estimate.centre = centre - estimate.normal.dot(centre - plane.point) * estimate.normal;
  bool over = false;
  for (size_t m = 0; m < estimate.markers.size(); ++m) {
    const MarkerObservation& obs = estimate.markers[m];
    const double bound = obs.source == CornerSource::kDepth
                             ? options_.max_corner_residual_m
                             : std::max(options_.max_corner_residual_m, 3.0 * obs.corner_sigma_m);
    for (int k = 0; k < 4; ++k) {
      const double r = estimate.normal.dot(obs.corners[k] - plane.point);
      estimate.corner_residuals_m.push_back(r);
      over = over || std::abs(r) > bound;
    }
  }
  estimate.rms_residual_m = plane.rms_m;
  estimate.max_residual_m = plane.max_abs_m;
  if (over) {
    throw LocalisationError("plane residual " + std::to_string(estimate.max_residual_m * 1e3) +
                            " mm exceeds the bound " +
                            std::to_string(options_.max_corner_residual_m * 1e3) +
                            " mm (depth corners; PnP corners: 3 sigma):\n" + estimate.report());
  }
  return estimate;
}

std::string PlaneEstimate::report() const {
  std::ostringstream s;
  s.precision(4);
  s << "plane centre [" << centre.transpose() << "] m, normal [" << normal.transpose() << "]\n";
  s << "corner residuals: rms " << rms_residual_m * 1e3 << " mm, max " << max_residual_m * 1e3
    << " mm (" << markers.size() << " markers)\n";
  for (size_t i = 0; i < markers.size(); ++i) {
    const MarkerObservation& m = markers[i];
    s << "  marker " << m.id << ": side " << m.mean_side_m * 1e3 << " mm, ";
    if (m.source == CornerSource::kDepth) {
      s << "depth plane rms " << m.depth_plane_rms_m * 1e3 << " mm over " << m.depth_pixels
        << " px";
    } else {
      s << "depth hole (" << m.depth_pixels << " px): PnP pose, range uncertainty "
        << m.corner_sigma_m * 1e3 << " mm (1 sigma), bound 3 sigma";
    }
    s << ", residuals";
    for (int k = 0; k < 4 && i * 4 + k < corner_residuals_m.size(); ++k)
      s << ' ' << corner_residuals_m[i * 4 + k] * 1e3;
    s << " mm\n";
  }
  if (!missing_ids.empty()) s << "  not detected: " << idList(missing_ids) << "\n";
  if (!duplicate_ids.empty())
    s << "  detected more than once (not used): " << idList(duplicate_ids) << "\n";
  if (!ignored_ids.empty()) s << "  ignored (not on the board): " << idList(ignored_ids) << "\n";
  return s.str();
}

}  // namespace ius::perception
