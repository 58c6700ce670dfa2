#pragma once
// What the RT loop did with an operator command: applied, or refused with the reason. The RT side
// fills a fixed-size CommandResult (no strings: it must not allocate) and sends it back through
// an SPSC ring; the command server turns it into the reply line with describeCommandResult().
// So `ok` means "applied by the RT loop", never only "queued" (docs/command-protocol.md).
#include <cstdint>
#include <string>

#include "control/runtime/command.hpp"

namespace ius::runtime {

enum class Refusal : std::uint8_t {
  kNone,               // applied
  kSafetyLatched,      // a safety stop is latched: `reset` first
  kRestarted,          // the process has (re)started: `reset` first, nothing moves before it
  kDrivesDisabled,     // the drives are not in Operation Enabled
  kNoFeedback,         // no complete joint feedback yet
  kNoMesh,             // a surface command without a surface model
  kNotOnSurface,       // the probe's surface point is not valid (off the chart)
  kOrientation,        // the probe axis is off the normal by more than the watch allows
  kNotTared,           // the F/T sensor has no verified out-of-contact tare yet
  kNotInContactMode,   // raster or path before contact
  kJointPosition,      // a move target outside the joint range: index, value, limit
  kJointVelocity,      // the move's peak velocity above the joint's limit: index, value, limit
  kJointAcceleration,  // the move's peak acceleration above the limit: index, value, limit
  kProbeSpeed,         // the move's peak probe speed above the limit: value, limit
  kSetpointRejected,   // the setpoint generator refused the pattern (value: its code)
  kResetRefused,       // reset could not re-enable the drives (value: the drive index, -1 all)
  kNotAcknowledged,    // server side: the RT loop did not answer in time
  kWaypointsFull,      // a path's points (value) exceed the free waypoints (index) of (limit)
};

struct CommandResult {
  std::uint64_t sequence = 0;  // Command::sequence it answers
  CommandType type = CommandType::kHold;
  Refusal refusal = Refusal::kNone;
  int index = -1;      // joint index (0-based) where the refusal names one; free waypoints
  double value = 0.0;  // the offending value
  double limit = 0.0;  // the limit it broke
};

const char* toString(Refusal refusal) noexcept;

// "ok <command> <sequence>" or "error <command>: <reason naming the field and the value>".
std::string describeCommandResult(const CommandResult& result);

}  // namespace ius::runtime
