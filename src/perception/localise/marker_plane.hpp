#pragma once
// Localises the phantom's plane from the board's ArUco markers around it (3 or more of them).
//
// Method: MarkerDetector finds every marker (grey, BGR or BGRA image; corners sub-pixel, poses
// by PnP with the intrinsics and their distortion). Ids the board does not name are ignored and
// listed; a board id seen more than once is named as a duplicate and not used (which copy is the
// real one cannot be told). Any 3 or more of the board's markers seen exactly once localise.
// Each such marker's corners are back-projected along their (undistorted) rays onto a plane
// fitted to the depth pixels under and around it. Depth instead of per-marker PnP: single-marker
// PnP suffers from the planar pose ambiguity and its range comes from the marker's apparent size
// (about 1 mm at 0.45 m), whereas a plane fit over ~1000 depth pixels averages the D435 noise
// down to a few hundredths of a millimetre. A marker with fewer than min_depth_pixels valid depth
// pixels (a depth hole) falls back to its PnP pose (of the two IPPE poses, the one whose normal
// agrees with the depth-based markers), with its range uncertainty; the report says so.
// The corners go to the base frame with the camera pose (FK times hand-eye); the plane is the
// fit to all corners weighted by 1/sigma^2 (depth corners: the depth plane's standard error;
// PnP corners: their range sigma), the centre is the mean of the marker centres (projected onto
// the plane) and the normal points toward the camera. Residual check: every depth corner within
// max_corner_residual_m of the plane, every PnP corner within max(that, 3 sigma).
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "board/board.hpp"
#include "perception/core/camera_intrinsics.hpp"
#include "perception/core/rgbd_frame.hpp"
#include "perception/localise/marker_detector.hpp"

namespace ius::perception {

struct LocalisationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MarkerPlaneOptions {
  std::string dictionary = "DICT_4X4_50";
  double marker_size_m = 0.04;
  std::vector<int> ids = {0, 1, 2, 3};
  board::MarkerDetector detector;  // detector parameters, from the board
  // Bound on any depth-based corner's distance from the fitted plane, and on a marker's side
  // length error.
  double max_corner_residual_m = 0.0015;
  double max_side_error_m = 0.003;
  double depth_region_scale = 1.4;  // depth plane region: the marker quad scaled about its centre
  int min_depth_pixels = 50;        // fewer: the marker falls back to its PnP pose
};

enum class CornerSource { kDepth, kPnp };

struct MarkerObservation {
  int id = 0;
  std::array<Eigen::Vector2d, 4> pixels;   // OpenCV order TL, TR, BR, BL
  std::array<Eigen::Vector3d, 4> corners;  // base frame
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  CornerSource source = CornerSource::kDepth;
  int depth_pixels = 0;
  double depth_plane_rms_m = 0.0;
  double corner_sigma_m = 0.0;  // 1-sigma of each corner along the plane normal (fit weight)
  double mean_side_m = 0.0;
};

struct PlaneEstimate {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // base frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, toward the camera
  std::vector<MarkerObservation> markers;             // the used ones, in options.ids order
  std::vector<double> corner_residuals_m;             // signed, 4 per used marker
  double rms_residual_m = 0.0;
  double max_residual_m = 0.0;
  std::vector<int> missing_ids;    // board ids not seen
  std::vector<int> duplicate_ids;  // board ids seen more than once (not used)
  std::vector<int> ignored_ids;    // detected ids the board does not name
  std::string report() const;      // human-readable quality report
};

MarkerPlaneOptions markerOptionsFromBoard(const board::Markers& markers);

class MarkerPlaneLocaliser {
 public:
  MarkerPlaneLocaliser(CameraIntrinsics intrinsics, MarkerPlaneOptions options);

  // Detects and localises. Throws LocalisationError naming the missing and duplicated ids when
  // fewer than 3 board markers are usable, or the residual and its bound (with the report);
  // std::invalid_argument for an image type other than grey, BGR or BGRA.
  PlaneEstimate localise(const RgbdFrame& frame) const;
  // The same from detections made elsewhere (MarkerDetector on frame.color).
  PlaneEstimate localise(const RgbdFrame& frame, const std::vector<DetectedMarker>& found) const;

  const MarkerDetector& detector() const { return detector_; }

 private:
  CameraIntrinsics intrinsics_;
  MarkerPlaneOptions options_;
  MarkerDetector detector_;
};

}  // namespace ius::perception
