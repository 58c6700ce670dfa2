// Fuzz target: the operator command line parser (runtime/command_parser.hpp) with the sim board's
// limits. Oracle beyond "no crash": a parse gives a command or an error, never both or neither,
// and every accepted number is finite and inside the documented range (docs/command-protocol.md).
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "board/board.hpp"
#include "control/runtime/command_parser.hpp"
#include "fuzz_support.hpp"

using namespace ius;

namespace {

const runtime::CommandLimits& simLimits() {
  static const runtime::CommandLimits limits =
      runtime::commandLimitsFromBoard(board::loadBoard(IUS_BOARDS_DIR "/sim"));
  return limits;
}

void require(bool holds) {
  if (!holds) std::abort();
}

bool within(double value, double low, double high) {
  return std::isfinite(value) && value >= low && value <= high;
}

void checkAccepted(const runtime::Command& c, const runtime::CommandLimits& l) {
  const double extent = l.raster_extent_max_m;
  switch (c.type) {
    case runtime::CommandType::kMoveJoints:
      for (int i = 0; i < 7; ++i)
        require(within(c.joints_rad[i], l.joint_min_rad[i], l.joint_max_rad[i]));
      require(within(c.duration_s, 0.0, l.move_duration_max_s) && c.duration_s > 0.0);
      break;
    case runtime::CommandType::kApproach:
      require(within(c.s1_m, -extent, extent) && within(c.s2_m, -extent, extent));
      require(within(c.height_m, 0.0, l.approach_height_max_m));
      break;
    case runtime::CommandType::kContact:
      require(within(c.distance_m, l.contact_distance_min_m, l.contact_distance_max_m));
      break;
    case runtime::CommandType::kRaster: {
      const runtime::RasterPattern& r = c.raster;
      require(within(r.s1_start_m, -extent, extent) && within(r.s2_start_m, -extent, extent));
      require(within(r.length_m, 0.0, extent) && r.length_m > 0.0);
      require(within(r.width_m, 0.0, extent));
      require(within(r.spacing_m, 0.0, extent) && r.spacing_m > 0.0);
      require(within(r.speed_m_s, 0.0, l.probe_speed_max_m_s) && r.speed_m_s > 0.0);
      require(r.width_m / r.spacing_m <= 1000.0);
      break;
    }
    default:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const runtime::CommandLimits& limits = simLimits();
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  const runtime::CommandParse parse = runtime::parseCommand(line, limits);
  require(parse.command.has_value() != !parse.error.empty());
  if (parse.command) checkAccepted(*parse.command, limits);
  return 0;
}
