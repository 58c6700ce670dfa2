#include <catch2/catch.hpp>
#include <string>

#include "board/board.hpp"
#include "control/runtime/command_parser.hpp"
#include "control/runtime/command_result.hpp"

using ius::runtime::CommandType;
using ius::runtime::parseCommand;

namespace {

const ius::runtime::CommandLimits& simLimits() {
  static const auto limits =
      ius::runtime::commandLimitsFromBoard(ius::board::loadBoard(IUS_BOARDS_DIR "/sim"));
  return limits;
}

std::string errorOf(const std::string& line) {
  const auto parse = parseCommand(line, simLimits());
  REQUIRE_FALSE(parse.command.has_value());
  return parse.error;
}

}  // namespace

TEST_CASE("command parser: argument-free commands", "[runtime][command]") {
  for (auto [text, type] : {std::pair{"hold", CommandType::kHold},
                            {"gravity", CommandType::kGravity},
                            {"stop", CommandType::kStop},
                            {"reset", CommandType::kReset},
                            {"status", CommandType::kStatus}}) {
    const auto parse = parseCommand(std::string("  ") + text + " \r\n", simLimits());
    REQUIRE(parse.command.has_value());
    CHECK(parse.command->type == type);
    CHECK(std::string(ius::runtime::toString(type)) == text);
  }
  CHECK(errorOf("hold 1") == "hold: expected 0 arguments (no arguments), got 1");
}

TEST_CASE("command parser: move_joints with limits from the board", "[runtime][command]") {
  const auto parse = parseCommand("move_joints 0 -0.785 0 -2.356 0 1.571 0.785 2.5", simLimits());
  REQUIRE(parse.command.has_value());
  CHECK(parse.command->type == CommandType::kMoveJoints);
  CHECK(parse.command->joints_rad[1] == -0.785);
  CHECK(parse.command->joints_rad[6] == 0.785);
  CHECK(parse.command->duration_s == 2.5);
  CHECK(errorOf("move_joints 0 0 0") ==
        "move_joints: expected 8 arguments (q1..q7 in rad, duration in s), got 3");
  // q4 of the Panda must be in [-3.0718, -0.0698].
  CHECK(errorOf("move_joints 0 0 0 0.5 0 1 0 2") ==
        "move_joints: q4 = 0.5 is outside [-3.0718, -0.0698] rad");
  CHECK(errorOf("move_joints 0 0 abc -1 0 1 0 2") == "move_joints: q3 = 'abc' is not a number");
  CHECK(errorOf("move_joints 0 0 0 -1 0 1 0 nan") == "move_joints: duration = nan is not finite");
  CHECK(errorOf("move_joints 0 0 0 -1 0 1 0 0") == "move_joints: duration = 0 must be > 0 s");
  CHECK(errorOf("move_joints 0 0 0 -1 0 1 0 1x") == "move_joints: duration = '1x' is not a number");
}

TEST_CASE("command parser: approach, contact and raster", "[runtime][command]") {
  auto parse = parseCommand("approach 0.01 -0.02 0.05", simLimits());
  REQUIRE(parse.command.has_value());
  CHECK(parse.command->s1_m == 0.01);
  CHECK(parse.command->s2_m == -0.02);
  CHECK(parse.command->height_m == 0.05);
  CHECK(errorOf("approach 0 0 -0.1") == "approach: height = -0.1 is outside [0, 0.3] m");

  parse = parseCommand("contact -0.004", simLimits());
  REQUIRE(parse.command.has_value());
  CHECK(parse.command->distance_m == -0.004);
  // The sim board allows at most 12 mm penetration.
  CHECK(errorOf("contact -0.02") == "contact: d_d = -0.02 is outside [-0.012, 0.05] m");

  parse = parseCommand("raster -0.02 -0.01 0.04 0.02 0.005 0.01", simLimits());
  REQUIRE(parse.command.has_value());
  const auto& r = parse.command->raster;
  CHECK(r.s1_start_m == -0.02);
  CHECK(r.s2_start_m == -0.01);
  CHECK(r.length_m == 0.04);
  CHECK(r.width_m == 0.02);
  CHECK(r.spacing_m == 0.005);
  CHECK(r.speed_m_s == 0.01);
  CHECK(errorOf("raster 0 0 0.04 0.02 0.005 0.2") ==
        "raster: speed = 0.2 is outside [0, 0.05] m/s");
  CHECK(errorOf("raster 0 0 0.04 0.02 0 0.01") == "raster: spacing = 0 must be > 0 m");
}

TEST_CASE("command parser: unknown and empty lines", "[runtime][command]") {
  CHECK_THAT(errorOf("fly 1 2"),
             Catch::StartsWith("unknown command 'fly' (expected one of: hold,"));
  CHECK_THAT(errorOf("   "), Catch::StartsWith("empty command"));
  CHECK_THAT(errorOf("HOLD"), Catch::StartsWith("unknown command 'HOLD'"));
}

TEST_CASE("command parser: path with up to 24 points", "[runtime][command]") {
  auto parse = parseCommand("path 0.01 0.001 -0.002 0.02 -0.002\t0.02 0.01", simLimits());
  REQUIRE(parse.command.has_value());
  const auto& path = parse.command->path;
  CHECK(parse.command->type == CommandType::kPath);
  CHECK(std::string(ius::runtime::toString(CommandType::kPath)) == "path");
  CHECK(path.speed_m_s == 0.01);
  REQUIRE(path.count == 3);
  CHECK(path.s1_m[0] == 0.001);
  CHECK(path.s2_m[0] == -0.002);
  CHECK(path.s1_m[2] == 0.02);
  CHECK(path.s2_m[2] == 0.01);

  // 24 points at the widest text the planner writes still fit the 512-byte line.
  std::string line = "path 0.050000";
  for (int i = 0; i < 24; ++i) line += " -0.299999 -0.299999";
  CHECK(line.size() < 512);
  parse = parseCommand(line, simLimits());
  REQUIRE(parse.command.has_value());
  CHECK(parse.command->path.count == 24);
  CHECK(parse.command->path.s2_m[23] == -0.299999);
  CHECK(errorOf(line + " 0 0") ==
        "path: points = 25 exceeds 24 per line: send the rest in another path");

  CHECK(errorOf("path 0.01") ==
        "path: expected speed in m/s then 1 to 24 points s1 s2 in m, "
        "got 1 argument");
  CHECK(errorOf("path 0.01 0.02") ==
        "path: expected speed in m/s then 1 to 24 points s1 s2 in m, "
        "got 2 arguments");
  CHECK(errorOf("path 0.01 0 0 0.01") ==
        "path: expected speed in m/s then 1 to 24 points s1 s2 in m, got 4 arguments");
  // The sim board's probe speed limit is 0.05 m/s.
  CHECK(errorOf("path 0.06 0 0") == "path: speed = 0.06 is outside [0, 0.05] m/s");
  CHECK(errorOf("path 0 0 0") == "path: speed = 0 must be > 0 m/s");
  CHECK(errorOf("path 0.01 0 0 0.31 0") == "path: s1[2] = 0.31 is outside [-0.3, 0.3] m");
  CHECK(errorOf("path 0.01 0 0 0.1 -0.4") == "path: s2[2] = -0.4 is outside [-0.3, 0.3] m");
  CHECK(errorOf("path 0.01 0 x") == "path: s2[1] = 'x' is not a number");
  CHECK(errorOf("path 0.01 inf 0") == "path: s1[1] = inf is not finite");
}

TEST_CASE("command result: path refusals name the field and the value", "[runtime][command]") {
  ius::runtime::CommandResult result;
  result.type = CommandType::kPath;
  result.sequence = 7;
  CHECK(ius::runtime::describeCommandResult(result) == "ok path 7");
  result.refusal = ius::runtime::Refusal::kWaypointsFull;
  result.value = 24;
  result.index = 10;
  result.limit = 128;
  CHECK(ius::runtime::describeCommandResult(result) ==
        "error path: points = 24 do not fit: 10 of 128 waypoints free");
  result.refusal = ius::runtime::Refusal::kNotInContactMode;
  CHECK(ius::runtime::describeCommandResult(result) ==
        "error path: mode = not in contact: send contact before path");
  result.type = CommandType::kRaster;
  CHECK(ius::runtime::describeCommandResult(result) ==
        "error raster: mode = not in contact: send contact before raster");
}
