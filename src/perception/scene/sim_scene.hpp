#pragma once
// The simulated work cell perception sees: a table plane, ArUco markers lying on it and the
// ground-truth phantom mesh (the same mesh the plant uses for contact), all in the robot base
// frame.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "board/board.hpp"
#include "perception/core/mesh.hpp"
#include "perception/scene/triangle_bvh.hpp"

namespace ius::perception {

// A square marker flat on the table. The marker image's x runs along x_axis, its y (down in the
// image) along -(normal x x_axis); corners follow OpenCV order TL, TR, BR, BL.
struct MarkerPlacement {
  int id = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
};

struct SceneConfig {
  Eigen::Vector3d table_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d table_normal = Eigen::Vector3d::UnitZ();
  std::string dictionary = "DICT_4X4_50";
  double marker_size_m = 0.04;
  std::vector<MarkerPlacement> markers;
  Mesh phantom;                                    // base frame
  Eigen::Vector3d table_albedo{0.70, 0.68, 0.62};  // linear RGB
  Eigen::Vector3d phantom_albedo{0.85, 0.62, 0.55};
};

class SimScene {
 public:
  // Throws std::invalid_argument for a bad dictionary, marker size, id or an empty phantom.
  explicit SimScene(SceneConfig config);

  const SceneConfig& config() const { return config_; }
  const TriangleBvh& phantom() const { return *phantom_bvh_; }

  // The four corners of marker i (index into config().markers), OpenCV order.
  std::array<Eigen::Vector3d, 4> markerCorners(int i) const;

  // Albedo (linear RGB) of the table at a point on it: marker texture or table colour.
  Eigen::Vector3d tableAlbedo(const Eigen::Vector3d& point) const;

  // Ground truth for localisation: mean of the marker centres and the table normal.
  Eigen::Vector3d markerCentre() const;

 private:
  SceneConfig config_;
  std::unique_ptr<TriangleBvh> phantom_bvh_;
  std::vector<cv::Mat> textures_;  // CV_8U marker images including the black border
  std::vector<Eigen::Vector3d> y_axes_;
};

// Four markers at the corners of a square of half-side `half_side_m` around `centre` on the
// table, with the board's dictionary, size and ids (the first four).
SceneConfig defaultSceneConfig(const board::Markers& markers, const Mesh& phantom,
                               const Eigen::Vector3d& centre, double half_side_m);

}  // namespace ius::perception
