#pragma once
#include <cstddef>
#include <cstdint>

namespace ius::safety {

// What the monitor watches. Each has a reaction (SafetyModel::reaction).
enum class Watch : std::uint8_t {
  kContactForceWarn,  // |F . n| above the warning level
  kContactForce,      // |F . n| above the limit
  kTotalForce,        // |F| above the total limit
  kProbeSpeed,        // |v_tcp|
  kJointPosition,     // q + braking distance outside the joint range
  kJointVelocity,
  kJointTorque,  // commanded torque beyond torque_max
  kWorkspace,    // TCP outside the workspace box
  kKeepOut,      // a tool frame closer than the margin to the keep-out plane (table)
  kPenetration,  // d < -penetration_max
  kOrientation,  // probe axis deviates from -n by more than orientation_max
  kJointsAge,    // no joint reported within joints_s: the whole arm's feedback is stale
  kJointLost,    // some joint (a drive or node) did not report within joints_s; the others did
  kFtAge,
  kMeshAge,
  kCommandAge,
  kOverrun,        // more consecutive overruns than overrun_cycles_max
  kNonFinite,      // an input is NaN/Inf
  kFtSaturated,    // the F/T sensor reads at its range: the true force is unknown, at least that
  kOperatorStop,   // the operator's `stop` (or SIGTERM/SIGINT): a category-1 stop, latched
  kDriveDisabled,  // a drive left Operation Enabled while torque was commanded (fault, quick stop)
  kJointFeedback,  // a joint's position does not follow its own velocity (a stuck encoder)
  kReset,          // not a watch: an explicit reset, recorded in the log
};
inline constexpr std::size_t kWatchCount = static_cast<std::size_t>(Watch::kReset);

// Ordered by severity: a stronger reaction always wins.
enum class Reaction : std::uint8_t {
  kWarn,     // record only
  kClamp,    // limit the command, keep running (not latched)
  kRetreat,  // reflex retreat along the normal (latched)
  kStop1,    // category 1: damp to rest, then torque off (latched)
  kStop0,    // category 0: torque off now (latched)
};

enum class SafetyState : std::uint8_t { kNormal, kRetreat, kStop1, kStop0 };

const char* toString(Watch watch);
const char* toString(Reaction reaction);
const char* toString(SafetyState state);

}  // namespace ius::safety
