#include <catch2/catch.hpp>
#include <string>

#include "board/board.hpp"
#include "control/runtime/command_parser.hpp"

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
