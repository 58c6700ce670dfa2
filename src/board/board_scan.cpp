// The optional `scan:` section: surface preparation (orientation smoothing, chart placement)
// and the setpoint generator's limits. Absent fields keep Scan's defaults.
#include "board/board_sections.hpp"

namespace ius::board {

namespace {

void parseMotionLimit(const YamlField& field, MotionLimit& limit) {
  field.allowKeys({"velocity", "acceleration", "jerk"});
  if (auto f = field.find("velocity")) limit.velocity = f->positive();
  if (auto f = field.find("acceleration")) limit.acceleration = f->positive();
  if (auto f = field.find("jerk")) limit.jerk = f->positive();
}

void parsePattern(const YamlField& field, Scan::Pattern& pattern) {
  field.allowKeys({"region", "kind", "overlap", "speed_m_s", "approach_height_m",
                   "retract_height_m", "press_m"});
  if (auto f = field.find("region")) pattern.region = f->text();
  if (auto f = field.find("kind")) pattern.kind = f->oneOf({"coverage", "raster"});
  if (auto f = field.find("overlap")) pattern.overlap = f->numberIn(0.0, 0.9);
  if (auto f = field.find("speed_m_s")) pattern.speed_m_s = f->numberIn(1e-4, 0.05);
  if (auto f = field.find("approach_height_m")) pattern.approach_height_m = f->numberIn(0.0, 0.05);
  if (auto f = field.find("retract_height_m")) pattern.retract_height_m = f->numberIn(0.0, 0.3);
  if (auto f = field.find("press_m")) pattern.press_m = f->numberIn(0.0, 0.005);
}

}  // namespace

void parseScan(const YamlField& field, Scan& scan) {
  field.allowKeys({"orientation_smoothing_m", "chart_focus_radius_m", "chart_s1_direction",
                   "weld_tolerance_m", "region_radius_m", "region_max_angle_deg",
                   "smooth_max_edge_m", "envelope_bridge_radius_m", "envelope_spacing_m",
                   "envelope_smoothing_m", "orientation_face_length_m", "orientation_face_width_m",
                   "orientation_face_length_direction", "orientation_face_depth_m",
                   "orientation_face_model", "tangent", "normal", "rotation", "pattern"});
  if (auto f = field.find("orientation_smoothing_m"))
    scan.orientation_smoothing_m = f->numberIn(0.0, 0.05);
  if (auto f = field.find("chart_focus_radius_m")) scan.chart_focus_radius_m = f->positive();
  if (auto f = field.find("chart_s1_direction")) scan.chart_s1_direction = f->unitVector();
  if (auto f = field.find("weld_tolerance_m")) scan.weld_tolerance_m = f->numberIn(0.0, 0.001);
  if (auto f = field.find("region_radius_m")) scan.region_radius_m = f->positive();
  if (auto f = field.find("region_max_angle_deg"))
    scan.region_max_angle_deg = f->numberIn(1.0, 180.0);
  if (auto f = field.find("smooth_max_edge_m")) scan.smooth_max_edge_m = f->numberIn(0.0, 0.05);
  if (auto f = field.find("envelope_bridge_radius_m"))
    scan.envelope_bridge_radius_m = f->numberIn(0.0, 0.05);
  if (auto f = field.find("envelope_spacing_m")) scan.envelope_spacing_m = f->numberIn(1e-4, 0.01);
  if (auto f = field.find("envelope_smoothing_m"))
    scan.envelope_smoothing_m = f->numberIn(0.0, 0.02);
  if (auto f = field.find("orientation_face_length_m"))
    scan.orientation_face_length_m = f->numberIn(0.0, 0.2);
  if (auto f = field.find("orientation_face_width_m"))
    scan.orientation_face_width_m = f->numberIn(0.0, 0.2);
  if (auto f = field.find("orientation_face_length_direction"))
    scan.orientation_face_length_direction = f->unitVector();
  if (auto f = field.find("orientation_face_model"))
    scan.orientation_face_resting = f->oneOf({"area", "resting"}) == "resting";
  if (auto f = field.find("orientation_face_depth_m"))
    scan.orientation_face_depth_m = f->numberIn(0.0, 0.01);
  if (auto f = field.find("tangent")) parseMotionLimit(*f, scan.tangent);
  if (auto f = field.find("normal")) parseMotionLimit(*f, scan.normal);
  if (auto f = field.find("rotation")) parseMotionLimit(*f, scan.rotation);
  if (auto f = field.find("pattern")) parsePattern(*f, scan.pattern);
}

}  // namespace ius::board
