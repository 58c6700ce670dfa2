#pragma once
// Localises the phantom's plane from the four ArUco markers around it.
//
// Method: OpenCV aruco with sub-pixel corner refinement gives the 16 corners in the image. Each
// corner is back-projected along its (sub-pixel) ray onto a plane fitted to the depth pixels under
// and around its marker. This uses depth instead of per-marker PnP: single-marker PnP suffers from
// the planar pose ambiguity (flips of the normal) and its range comes from the marker's apparent
// size (about 1 mm at 0.45 m), whereas a plane fit over ~1000 depth pixels averages the D435 noise
// down to a few hundredths of a millimetre. The corners go to the base frame with the camera pose
// (FK times hand-eye); the plane is the least-squares fit to all 16 corners there, the centre is
// the mean of the four marker centres (projected onto the plane) and the normal points toward the
// camera.
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "board/board.hpp"
#include "perception/core/camera_intrinsics.hpp"
#include "perception/core/rgbd_frame.hpp"

namespace ius::perception {

struct LocalisationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MarkerPlaneOptions {
  std::string dictionary = "DICT_4X4_50";
  double marker_size_m = 0.04;
  std::vector<int> ids = {0, 1, 2, 3};
  // Bound on any corner's distance from the fitted plane, and on a marker's side length error.
  double max_corner_residual_m = 0.0015;
  double max_side_error_m = 0.003;
  double depth_region_scale = 1.4;  // depth plane region: the marker quad scaled about its centre
  int min_depth_pixels = 50;
};

struct MarkerObservation {
  int id = 0;
  std::array<Eigen::Vector2d, 4> pixels;   // OpenCV order TL, TR, BR, BL
  std::array<Eigen::Vector3d, 4> corners;  // base frame
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int depth_pixels = 0;
  double depth_plane_rms_m = 0.0;
  double mean_side_m = 0.0;
};

struct PlaneEstimate {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // base frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, toward the camera
  std::vector<MarkerObservation> markers;             // in options.ids order
  std::vector<double> corner_residuals_m;             // signed, 16 values
  double rms_residual_m = 0.0;
  double max_residual_m = 0.0;
  std::string report() const;  // human-readable quality report
};

MarkerPlaneOptions markerOptionsFromBoard(const board::Markers& markers);

class MarkerPlaneLocaliser {
 public:
  MarkerPlaneLocaliser(CameraIntrinsics intrinsics, MarkerPlaneOptions options);

  // Throws LocalisationError naming the missing marker ids, or the residual and its bound.
  PlaneEstimate localise(const RgbdFrame& frame) const;

 private:
  CameraIntrinsics intrinsics_;
  MarkerPlaneOptions options_;
};

}  // namespace ius::perception
