#include "control/runtime/command_parser.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace ius::runtime {

const char* toString(CommandType type) noexcept {
  switch (type) {
    case CommandType::kHold:
      return "hold";
    case CommandType::kGravity:
      return "gravity";
    case CommandType::kMoveJoints:
      return "move_joints";
    case CommandType::kApproach:
      return "approach";
    case CommandType::kContact:
      return "contact";
    case CommandType::kRaster:
      return "raster";
    case CommandType::kStop:
      return "stop";
    case CommandType::kReset:
      return "reset";
    case CommandType::kStatus:
      return "status";
    case CommandType::kPath:
      return "path";
  }
  return "unknown";
}

CommandLimits commandLimitsFromBoard(const board::Board& board) {
  CommandLimits limits;
  for (int i = 0; i < 7; ++i) {
    limits.joint_min_rad[i] = board.limits.joints.position_min[i];
    limits.joint_max_rad[i] = board.limits.joints.position_max[i];
  }
  limits.contact_distance_min_m = -board.limits.penetration_max_m;
  limits.probe_speed_max_m_s = board.limits.probe_speed_max_m_s;
  return limits;
}

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// Parses one argument; on failure fills `error` naming the command, field and the text.
class ArgumentReader {
 public:
  ArgumentReader(std::string_view command, const std::vector<std::string_view>& words,
                 std::string& error)
      : command_(command), words_(words), error_(error) {}

  bool count(std::size_t expected, const char* usage) {
    if (words_.size() - 1 == expected) return true;
    error_ = std::string(command_) + ": expected " + std::to_string(expected) + " argument" +
             (expected == 1 ? "" : "s") + " (" + usage + "), got " +
             std::to_string(words_.size() - 1);
    return false;
  }

  // Argument `index` (1-based) as a finite number within [low, high].
  bool read(std::size_t index, const std::string& field, double low, double high, const char* unit,
            double& out) {
    const std::string text(words_[index]);
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || errno == ERANGE) {
      error_ = std::string(command_) + ": " + field + " = '" + text + "' is not a number";
      return false;
    }
    if (!std::isfinite(value)) {
      error_ = std::string(command_) + ": " + field + " = " + text + " is not finite";
      return false;
    }
    if (value < low || value > high) {
      error_ = std::string(command_) + ": " + field + " = " + text + " is outside [" + number(low) +
               ", " + number(high) + "] " + unit;
      return false;
    }
    out = value;
    return true;
  }

 private:
  std::string_view command_;
  const std::vector<std::string_view>& words_;
  std::string& error_;
};

constexpr const char* kKnown =
    "hold, gravity, move_joints, approach, contact, raster, path, stop, reset, status";

}  // namespace

CommandParse parseCommand(std::string_view line, const CommandLimits& limits) {
  CommandParse parse;
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  const std::vector<std::string_view> words = splitWords(line);
  if (words.empty()) {
    parse.error = "empty command (expected one of: " + std::string(kKnown) + ")";
    return parse;
  }
  const std::string_view name = words[0];
  ArgumentReader args(name, words, parse.error);
  Command command;
  const auto simple = [&](CommandType type) {
    if (!args.count(0, "no arguments")) return false;
    command.type = type;
    return true;
  };

  bool ok = false;
  if (name == "hold") {
    ok = simple(CommandType::kHold);
  } else if (name == "gravity") {
    ok = simple(CommandType::kGravity);
  } else if (name == "stop") {
    ok = simple(CommandType::kStop);
  } else if (name == "reset") {
    ok = simple(CommandType::kReset);
  } else if (name == "status") {
    ok = simple(CommandType::kStatus);
  } else if (name == "move_joints") {
    command.type = CommandType::kMoveJoints;
    ok = args.count(8, "q1..q7 in rad, duration in s");
    for (int i = 0; ok && i < 7; ++i) {
      ok =
          args.read(static_cast<std::size_t>(i + 1), "q" + std::to_string(i + 1),
                    limits.joint_min_rad[i], limits.joint_max_rad[i], "rad", command.joints_rad[i]);
    }
    if (ok) {
      ok = args.read(8, "duration", 0.0, limits.move_duration_max_s, "s", command.duration_s);
      if (ok && command.duration_s <= 0.0) {
        parse.error = "move_joints: duration = " + std::string(words[8]) + " must be > 0 s";
        ok = false;
      }
    }
  } else if (name == "approach") {
    command.type = CommandType::kApproach;
    const double extent = limits.raster_extent_max_m;
    const bool with_psi = words.size() == 5;
    ok = (with_psi || args.count(3, "s1 s2 in m, height in m, optionally psi in rad")) &&
         args.read(1, "s1", -extent, extent, "m", command.s1_m) &&
         args.read(2, "s2", -extent, extent, "m", command.s2_m) &&
         args.read(3, "height", 0.0, limits.approach_height_max_m, "m", command.height_m) &&
         (!with_psi || args.read(4, "psi", -M_PI, M_PI, "rad", command.psi_rad));
  } else if (name == "contact") {
    command.type = CommandType::kContact;
    ok = args.count(1, "d_d in m, negative into tissue") &&
         args.read(1, "d_d", limits.contact_distance_min_m, limits.contact_distance_max_m, "m",
                   command.distance_m);
  } else if (name == "raster") {
    command.type = CommandType::kRaster;
    const double extent = limits.raster_extent_max_m;
    RasterPattern& r = command.raster;
    ok = args.count(6, "s1 s2 length width spacing in m, speed in m/s") &&
         args.read(1, "s1", -extent, extent, "m", r.s1_start_m) &&
         args.read(2, "s2", -extent, extent, "m", r.s2_start_m) &&
         args.read(3, "length", 0.0, extent, "m", r.length_m) &&
         args.read(4, "width", 0.0, extent, "m", r.width_m) &&
         args.read(5, "spacing", 0.0, extent, "m", r.spacing_m) &&
         args.read(6, "speed", 0.0, limits.probe_speed_max_m_s, "m/s", r.speed_m_s);
    if (ok && r.length_m <= 0.0) {
      parse.error = "raster: length = " + std::string(words[3]) + " must be > 0 m";
      ok = false;
    } else if (ok && r.spacing_m <= 0.0) {
      parse.error = "raster: spacing = " + std::string(words[5]) + " must be > 0 m";
      ok = false;
    } else if (ok && r.speed_m_s <= 0.0) {
      parse.error = "raster: speed = " + std::string(words[6]) + " must be > 0 m/s";
      ok = false;
    } else if (ok && r.width_m / r.spacing_m > 1000.0) {
      parse.error =
          "raster: width / spacing = " + number(r.width_m / r.spacing_m) + " lines exceeds 1000";
      ok = false;
    }
  } else if (name == "path") {
    command.type = CommandType::kPath;
    PathPoints& path = command.path;
    const std::size_t arguments = words.size() - 1;
    const double extent = limits.raster_extent_max_m;
    if (arguments < 3 || arguments % 2 == 0) {
      parse.error = "path: expected speed in m/s then 1 to " + std::to_string(kMaxPathPoints) +
                    " points s1 s2 in m, got " + std::to_string(arguments) + " argument" +
                    (arguments == 1 ? "" : "s");
    } else if ((arguments - 1) / 2 > static_cast<std::size_t>(kMaxPathPoints)) {
      parse.error = "path: points = " + std::to_string((arguments - 1) / 2) + " exceeds " +
                    std::to_string(kMaxPathPoints) + " per line: send the rest in another path";
    } else {
      ok = args.read(1, "speed", 0.0, limits.probe_speed_max_m_s, "m/s", path.speed_m_s);
      if (ok && path.speed_m_s <= 0.0) {
        parse.error = "path: speed = " + std::string(words[1]) + " must be > 0 m/s";
        ok = false;
      }
      path.count = static_cast<int>((arguments - 1) / 2);
      for (int i = 0; ok && i < path.count; ++i) {
        const std::size_t at = 2 + 2 * static_cast<std::size_t>(i);
        const std::string point = std::to_string(i + 1);
        ok = args.read(at, "s1[" + point + "]", -extent, extent, "m", path.s1_m[i]) &&
             args.read(at + 1, "s2[" + point + "]", -extent, extent, "m", path.s2_m[i]);
      }
    }
  } else {
    parse.error = "unknown command '" + std::string(name) + "' (expected one of: " + kKnown + ")";
    return parse;
  }
  if (ok) parse.command = command;
  return parse;
}

}  // namespace ius::runtime
