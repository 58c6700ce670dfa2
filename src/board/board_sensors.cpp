// Camera and fiducial markers: the perception side of the board.
#include "board/board_sections.hpp"

namespace ius::board {

Camera parseCamera(const YamlField& field) {
  field.allowKeys({"source", "color_device", "depth_device", "width", "height", "fx", "fy", "cx",
                   "cy", "depth_unit_m", "min_range_m", "max_range_m"});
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
  return camera;
}

Markers parseMarkers(const YamlField& field) {
  field.allowKeys({"dictionary", "size_m", "ids"});
  Markers markers;
  markers.dictionary = field.at("dictionary").text();
  markers.size_m = field.at("size_m").positive();
  const YamlField ids = field.at("ids");
  for (const auto& id : ids.sequence()) {
    markers.ids.push_back(static_cast<int>(id.integerIn(0, 1023)));
  }
  if (markers.ids.size() != 4) ids.fail("4 marker ids (one per corner of the phantom)");
  return markers;
}

}  // namespace ius::board
