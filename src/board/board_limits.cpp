#include <cmath>
#include <sstream>
#include <string>

#include "board/board_sections.hpp"

namespace ius::board {

namespace {

JointArray positiveJoints(const YamlField& field) {
  const JointArray values = field.vector<kArmDof>();
  if ((values.array() <= 0.0).any()) field.fail("7 numbers > 0");
  return values;
}

void parseJointLimits(const YamlField& field, JointLimits& joints) {
  field.allowKeys({"position_min", "position_max", "velocity_max", "torque_max", "braking_decel",
                   "torque_rate_max_nm_per_s"});
  joints.position_min = field.at("position_min").vector<kArmDof>();
  const YamlField max = field.at("position_max");
  joints.position_max = max.vector<kArmDof>();
  if ((joints.position_max.array() <= joints.position_min.array()).any()) {
    max.fail("each position_max above its position_min");
  }
  joints.velocity_max = positiveJoints(field.at("velocity_max"));
  joints.torque_max = positiveJoints(field.at("torque_max"));
  joints.braking_decel = positiveJoints(field.at("braking_decel"));
  joints.torque_rate_max_nm_per_s = field.at("torque_rate_max_nm_per_s").positive();
}

void parseForceLimits(const YamlField& field, ForceLimits& force) {
  field.allowKeys({"contact_warn_n", "contact_limit_n", "total_limit_n"});
  force.contact_warn_n = field.at("contact_warn_n").positive();
  const YamlField limit = field.at("contact_limit_n");
  force.contact_limit_n = limit.positive();
  if (force.contact_limit_n <= force.contact_warn_n) limit.fail("a limit above contact_warn_n");
  const YamlField total = field.at("total_limit_n");
  force.total_limit_n = total.positive();
  if (force.total_limit_n < force.contact_limit_n) total.fail("a limit >= contact_limit_n");
}

void parseInputAges(const YamlField& field, InputAges& ages) {
  field.allowKeys({"joints_s", "ft_s", "mesh_s", "command_s"});
  ages.joints = field.at("joints_s").positive();
  ages.ft = field.at("ft_s").positive();
  if (auto mesh = field.find("mesh_s")) ages.mesh = mesh->positive();
  ages.command = field.at("command_s").positive();
}

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// After probe_speed_max_m_s and stop1_duration_s, which it is checked against.
void parseFreeSpace(const YamlField& field, const Limits& limits, FreeSpaceSpeed& free_space) {
  field.allowKeys({"probe_speed_max_m_s", "tissue_box", "clearance_m"});
  const YamlField speed = field.at("probe_speed_max_m_s");
  free_space.probe_speed_max_m_s = speed.numberIn(0.0, 0.25);
  if (free_space.probe_speed_max_m_s <= limits.probe_speed_max_m_s) {
    speed.fail("a speed above limits.probe_speed_max_m_s (" + number(limits.probe_speed_max_m_s) +
               " m/s)");
  }
  const YamlField box = field.at("tissue_box");
  box.allowKeys({"min", "max"});
  free_space.tissue_min = box.at("min").vector<3>();
  const YamlField box_max = box.at("max");
  free_space.tissue_max = box_max.vector<3>();
  if ((free_space.tissue_max.array() <= free_space.tissue_min.array()).any()) {
    box_max.fail("a corner above tissue_box.min on every axis");
  }
  const YamlField clearance = field.at("clearance_m");
  free_space.clearance_m = clearance.positive();
  const double stopping = free_space.probe_speed_max_m_s * limits.stop1_duration_s;
  if (free_space.clearance_m < stopping) {
    clearance.fail("at least probe_speed_max_m_s x limits.stop1_duration_s = " + number(stopping) +
                   " m (a stop at the edge must end outside the box)");
  }
  free_space.enabled = true;
}

}  // namespace

void parseLimits(const YamlField& field, Limits& limits) {
  field.allowKeys({"joints", "force", "probe_speed_max_m_s", "workspace", "keep_out_plane",
                   "penetration_max_m", "orientation_max_deg", "input_age", "overrun_cycles_max",
                   "retreat_distance_m", "stop1_duration_s", "free_space"});
  parseJointLimits(field.at("joints"), limits.joints);
  parseForceLimits(field.at("force"), limits.force);
  limits.probe_speed_max_m_s = field.at("probe_speed_max_m_s").positive();

  const YamlField workspace = field.at("workspace");
  workspace.allowKeys({"min", "max"});
  limits.workspace_min = workspace.at("min").vector<3>();
  const YamlField workspace_max = workspace.at("max");
  limits.workspace_max = workspace_max.vector<3>();
  if ((limits.workspace_max.array() <= limits.workspace_min.array()).any()) {
    workspace_max.fail("a corner above workspace.min on every axis");
  }

  const YamlField plane = field.at("keep_out_plane");
  plane.allowKeys({"point", "normal", "margin_m"});
  limits.keep_out.point = plane.at("point").vector<3>();
  limits.keep_out.normal = plane.at("normal").unitVector();
  limits.keep_out_margin_m = plane.at("margin_m").nonNegative();

  limits.penetration_max_m = field.at("penetration_max_m").positive();
  limits.orientation_max_rad = field.at("orientation_max_deg").numberIn(0.1, 90.0) * M_PI / 180.0;
  parseInputAges(field.at("input_age"), limits.input_age_s);
  limits.overrun_cycles_max = static_cast<int>(field.at("overrun_cycles_max").integerIn(1, 1000));
  limits.retreat_distance_m = field.at("retreat_distance_m").positive();
  limits.stop1_duration_s = field.at("stop1_duration_s").numberIn(0.001, 10.0);
  if (auto free_space = field.find("free_space")) {
    parseFreeSpace(*free_space, limits, limits.free_space);
  }
}

}  // namespace ius::board
