#include "perception/scene/sim_scene.hpp"

#include <stdexcept>
#include <string>

#include "perception/core/aruco_dictionary.hpp"

namespace ius::perception {
namespace {
constexpr int kTexelsPerCell = 16;
// A white quiet zone around each printed marker, in marker cells (detection needs contrast).
constexpr double kQuietZoneCells = 1.0;
}  // namespace

SimScene::SimScene(SceneConfig config) : config_(std::move(config)) {
  if (!(config_.marker_size_m > 0.0 && config_.marker_size_m < 1.0)) {
    throw std::invalid_argument("markers.size_m = " + std::to_string(config_.marker_size_m) +
                                " must be in (0, 1) m");
  }
  if (config_.table_normal.norm() < 1e-9) {
    throw std::invalid_argument("scene table_normal is zero");
  }
  config_.table_normal.normalize();
  const cv::Ptr<cv::aruco::Dictionary> dictionary = arucoDictionary(config_.dictionary);
  const int cells = dictionary->markerSize + 2;
  for (const MarkerPlacement& m : config_.markers) {
    if (m.id < 0 || m.id >= dictionary->bytesList.rows) {
      throw std::invalid_argument("markers.ids: id " + std::to_string(m.id) + " is not in " +
                                  config_.dictionary);
    }
    cv::Mat image;
    cv::aruco::drawMarker(dictionary, m.id, cells * kTexelsPerCell, image, 1);
    textures_.push_back(image);
    Eigen::Vector3d x = m.x_axis - m.x_axis.dot(config_.table_normal) * config_.table_normal;
    y_axes_.push_back(config_.table_normal.cross(x.normalized()));
  }
  for (size_t i = 0; i < config_.markers.size(); ++i) {
    Eigen::Vector3d& x = config_.markers[i].x_axis;
    x = (x - x.dot(config_.table_normal) * config_.table_normal).normalized();
    // Markers lie on the table.
    Eigen::Vector3d& c = config_.markers[i].centre;
    c -= (c - config_.table_point).dot(config_.table_normal) * config_.table_normal;
  }
  phantom_bvh_ = std::make_unique<TriangleBvh>(config_.phantom);
}

std::array<Eigen::Vector3d, 4> SimScene::markerCorners(int i) const {
  const MarkerPlacement& m = config_.markers[static_cast<size_t>(i)];
  const Eigen::Vector3d x = m.x_axis * (config_.marker_size_m / 2);
  const Eigen::Vector3d up = y_axes_[static_cast<size_t>(i)] * (config_.marker_size_m / 2);
  return {m.centre - x + up, m.centre + x + up, m.centre + x - up, m.centre - x - up};
}

Eigen::Vector3d SimScene::tableAlbedo(const Eigen::Vector3d& point) const {
  const double s = config_.marker_size_m;
  for (size_t i = 0; i < config_.markers.size(); ++i) {
    const MarkerPlacement& m = config_.markers[i];
    const Eigen::Vector3d r = point - m.centre;
    const double a = r.dot(m.x_axis) / s;    // -0.5..0.5 across the marker
    const double b = r.dot(y_axes_[i]) / s;  // up
    const cv::Mat& tex = textures_[i];
    const double cells = tex.cols / static_cast<double>(kTexelsPerCell);
    const double quiet = 0.5 + kQuietZoneCells / cells;
    if (std::abs(a) > quiet || std::abs(b) > quiet) continue;
    if (std::abs(a) >= 0.5 || std::abs(b) >= 0.5) return Eigen::Vector3d::Constant(0.9);
    const int col = std::min(tex.cols - 1, static_cast<int>((a + 0.5) * tex.cols));
    const int row = std::min(tex.rows - 1, static_cast<int>((0.5 - b) * tex.rows));
    const double value = tex.at<unsigned char>(row, col) / 255.0;
    return Eigen::Vector3d::Constant(0.04 + 0.86 * value);
  }
  return config_.table_albedo;
}

Eigen::Vector3d SimScene::markerCentre() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const MarkerPlacement& m : config_.markers) sum += m.centre;
  return config_.markers.empty() ? sum : Eigen::Vector3d(sum / double(config_.markers.size()));
}

SceneConfig defaultSceneConfig(const board::Markers& markers, const Mesh& phantom,
                               const Eigen::Vector3d& centre, double half_side_m) {
  if (markers.ids.size() < 4) {
    throw std::invalid_argument("markers.ids has " + std::to_string(markers.ids.size()) +
                                " ids; the scene needs 4");
  }
  SceneConfig config;
  config.table_point = centre;
  config.dictionary = markers.dictionary;
  config.marker_size_m = markers.size_m;
  config.phantom = phantom;
  const double signs[4][2] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
  for (int i = 0; i < 4; ++i) {
    MarkerPlacement m;
    m.id = markers.ids[static_cast<size_t>(i)];
    m.centre = centre + Eigen::Vector3d(signs[i][0] * half_side_m, signs[i][1] * half_side_m, 0);
    // Slightly different in-plane rotations, as markers placed by hand would be.
    const double yaw = 0.15 * (i - 1.5);
    m.x_axis = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
    config.markers.push_back(m);
  }
  return config;
}

}  // namespace ius::perception
