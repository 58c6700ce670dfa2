#include "bus_rig.hpp"

#include <stdexcept>

namespace ius::integration {

namespace {

harness::HarnessRigOptions rigOptions(const BusRigOptions& options) {
  harness::HarnessRigOptions rig;
  rig.control_faults = options.control_faults;
  rig.start_height_m = options.start_height_m;
  return rig;
}

}  // namespace

BusRig::BusRig(const board::Board& board, const BusRigOptions& options)
    : rig_(board, rigOptions(options)) {}

bool BusRig::startup(int max_ms, bool reset) {
  try {
    rig_.startup(max_ms);  // the masters up, then 20 cycles with feedback, the core latched
  } catch (const std::runtime_error& error) {
    if (std::string(error.what()).find("did not start") != std::string::npos) return false;
    throw;
  }
  if (!reset) return true;
  runtime::Command reset_command;
  reset_command.type = runtime::CommandType::kReset;
  if (command(reset_command).refusal != runtime::Refusal::kNone) return false;
  // The drives go to Operation Enabled through the cycle.
  for (int c = 0; c < 200; ++c) {
    cycle();
    if (sim().allEnabled() && output().torque_enabled &&
        core().safetyData().state == safety::SafetyState::kNormal && cycles() > 20) {
      return true;
    }
  }
  return false;
}

runtime::CommandResult BusRig::command(runtime::Command command) {
  const core::ApplyOutcome outcome = rig_.apply(command);
  if (!outcome.pending) return outcome.result;
  runtime::CommandResult result;
  for (int c = 0; c < 2000; ++c) {
    cycle();
    if (rig_.takeDeferred(result)) return result;
  }
  return result;
}

void BusRig::runFor(double seconds) {
  const auto n = static_cast<std::int64_t>(seconds * board().control.rate_hz + 0.5);
  for (std::int64_t i = 0; i < n; ++i) cycle();
}

}  // namespace ius::integration
