#include <filesystem>

#include <Eigen/Geometry>

#include "board/board_error.hpp"
#include "board/board_sections.hpp"

namespace ius::board {

Eigen::Matrix3d rotationFromRpy(const Vector3& rpy) {
  const Eigen::AngleAxisd roll(rpy.x(), Vector3::UnitX());
  const Eigen::AngleAxisd pitch(rpy.y(), Vector3::UnitY());
  const Eigen::AngleAxisd yaw(rpy.z(), Vector3::UnitZ());
  return (yaw * pitch * roll).toRotationMatrix();
}

Offset parseOffset(const YamlField& field) {
  field.allowKeys({"xyz", "rpy"});
  Offset offset;
  offset.xyz = field.at("xyz").vector<3>();
  if (auto rpy = field.find("rpy")) offset.rpy = rpy->vector<3>();
  return offset;
}

namespace {

Payload parsePayload(const YamlField& field) {
  field.allowKeys({"name", "mass_kg", "com_m", "inertia", "on_ft_sensor"});
  Payload payload;
  payload.name = field.at("name").text();
  payload.mass_kg = field.at("mass_kg").nonNegative();
  payload.com_m = field.at("com_m").vector<3>();
  const YamlField inertia = field.at("inertia");
  payload.inertia = inertia.vector<6>();
  // ixx iyy izz must be >= 0 and satisfy the triangle inequality of a physical body.
  const auto& i = payload.inertia;
  if (i[0] < 0 || i[1] < 0 || i[2] < 0 || i[0] + i[1] < i[2] || i[1] + i[2] < i[0] ||
      i[0] + i[2] < i[1]) {
    inertia.fail(
        "[ixx iyy izz ixy ixz iyz] of a physical body (principal moments >= 0, "
        "triangle inequality)");
  }
  if (auto on_ft = field.find("on_ft_sensor")) payload.on_ft_sensor = on_ft->boolean();
  return payload;
}

}  // namespace

void parseRobot(const YamlField& field, const std::filesystem::path& board_dir, Robot& robot) {
  field.allowKeys({"urdf", "base_link", "flange_link", "gravity", "frames", "payloads"});
  const YamlField urdf = field.at("urdf");
  robot.urdf = board_dir / urdf.text();
  if (!std::filesystem::is_regular_file(robot.urdf))
    urdf.fail("a URDF file in " + board_dir.string());
  robot.base_link = field.at("base_link").text();
  robot.flange_link = field.at("flange_link").text();
  if (auto gravity = field.find("gravity")) robot.gravity = gravity->vector<3>();

  const YamlField frames = field.at("frames");
  if (!frames.isMap()) frames.fail("a mapping of frame name to {xyz, rpy}");
  for (const char* required : {"probe_tcp", "camera"}) {
    robot.frames.push_back({required, parseOffset(frames.at(required))});
  }
  if (auto ft_frame = frames.find("ft_sensor")) {
    robot.frames.push_back({"ft_sensor", parseOffset(*ft_frame)});
  }
  frames.allowKeys({"probe_tcp", "camera", "ft_sensor"});

  if (auto payloads = field.find("payloads")) {
    for (const auto& item : payloads->sequence()) robot.payloads.push_back(parsePayload(item));
  }
}

}  // namespace ius::board
