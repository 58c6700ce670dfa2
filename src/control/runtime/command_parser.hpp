#pragma once
// The command line protocol (docs/command-protocol.md): one command per line, words separated
// by spaces, numbers in SI units. parseCommand() is pure: the same line and limits always give
// the same Command or the same error, which names the field and the value.
#include <optional>
#include <string>
#include <string_view>

#include "board/board.hpp"
#include "control/runtime/command.hpp"

namespace ius::runtime {

struct CommandLimits {
  std::array<double, 7> joint_min_rad{};
  std::array<double, 7> joint_max_rad{};
  double move_duration_max_s = 600.0;
  double approach_height_max_m = 0.3;
  double contact_distance_min_m = -0.012;  // deepest d_d: -penetration_max
  double contact_distance_max_m = 0.05;
  double probe_speed_max_m_s = 0.05;
  double raster_extent_max_m = 0.3;  // |s1|, |s2|, length, width
};

// From the board's joint limits, penetration_max_m and probe_speed_max_m_s.
CommandLimits commandLimitsFromBoard(const board::Board& board);

struct CommandParse {
  std::optional<Command> command;
  std::string error;  // when !command: "<command>: <field> = <value> <why>"
};

CommandParse parseCommand(std::string_view line, const CommandLimits& limits);

}  // namespace ius::runtime
