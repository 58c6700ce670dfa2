// Camera and fiducial markers: the perception side of the board.
#include "board/board_sections.hpp"

#include <cmath>

namespace ius::board {

Camera parseCamera(const YamlField& field) {
  field.allowKeys({"source", "color_device", "depth_device", "width", "height", "fx", "fy", "cx",
                   "cy", "depth_unit_m", "min_range_m", "max_range_m", "distortion"});
  Camera camera;
  camera.source = field.at("source").oneOf({"sim", "v4l2", "recording"});
  if (camera.source == "v4l2") {
    camera.color_device = field.at("color_device").text();
    camera.depth_device = field.at("depth_device").text();
  }
  camera.width = static_cast<int>(field.at("width").integerIn(16, 8192));
  camera.height = static_cast<int>(field.at("height").integerIn(16, 8192));
  camera.fx = field.at("fx").positive();
  camera.fy = field.at("fy").positive();
  camera.cx = field.at("cx").numberIn(0.0, camera.width);
  camera.cy = field.at("cy").numberIn(0.0, camera.height);
  camera.depth_unit_m = field.at("depth_unit_m").positive();
  camera.min_range_m = field.at("min_range_m").positive();
  const YamlField max_range = field.at("max_range_m");
  camera.max_range_m = max_range.positive();
  if (camera.max_range_m <= camera.min_range_m) max_range.fail("a range above min_range_m");
  if (const auto distortion = field.find("distortion")) {
    const Eigen::Matrix<double, 5, 1> d = distortion->vector<5>();
    for (int i = 0; i < 5; ++i) {
      if (std::abs(d[i]) > 10.0)
        distortion->fail("5 coefficients k1 k2 p1 p2 k3, each within +-10");
      camera.distortion[static_cast<size_t>(i)] = d[i];
    }
  }
  return camera;
}

Markers parseMarkers(const YamlField& field) {
  field.allowKeys({"dictionary", "size_m", "ids", "detector"});
  Markers markers;
  markers.dictionary = field.at("dictionary").text();
  markers.size_m = field.at("size_m").positive();
  const YamlField ids = field.at("ids");
  for (const auto& id : ids.sequence()) {
    markers.ids.push_back(static_cast<int>(id.integerIn(0, 1023)));
  }
  if (markers.ids.size() < 3) ids.fail("3 or more marker ids (around the phantom)");
  for (size_t i = 0; i < markers.ids.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (markers.ids[i] == markers.ids[j]) ids.fail("distinct marker ids");
    }
  }
  if (const auto detector = field.find("detector")) {
    detector->allowKeys({"corner_refinement", "refinement_window_px", "adaptive_window_min_px",
                         "adaptive_window_max_px", "adaptive_window_step_px",
                         "min_marker_perimeter_rate", "max_corner_residual_m", "min_depth_pixels"});
    MarkerDetector& d = markers.detector;
    auto optionalInt = [&](const char* key, int& out, long low, long high) {
      if (const auto f = detector->find(key)) out = static_cast<int>(f->integerIn(low, high));
    };
    if (const auto f = detector->find("corner_refinement"))
      d.corner_refinement = f->oneOf({"none", "subpix", "contour"});
    optionalInt("refinement_window_px", d.refinement_window_px, 1, 50);
    optionalInt("adaptive_window_min_px", d.adaptive_window_min_px, 3, 99);
    optionalInt("adaptive_window_max_px", d.adaptive_window_max_px, 3, 199);
    optionalInt("adaptive_window_step_px", d.adaptive_window_step_px, 1, 99);
    optionalInt("min_depth_pixels", d.min_depth_pixels, 3, 1000000);
    if (const auto f = detector->find("min_marker_perimeter_rate"))
      d.min_marker_perimeter_rate = f->numberIn(0.001, 4.0);
    if (const auto f = detector->find("max_corner_residual_m"))
      d.max_corner_residual_m = f->numberIn(1e-6, 0.05);
    if (d.adaptive_window_max_px < d.adaptive_window_min_px)
      detector->at("adaptive_window_max_px").fail("a window at least adaptive_window_min_px");
  }
  return markers;
}

}  // namespace ius::board
