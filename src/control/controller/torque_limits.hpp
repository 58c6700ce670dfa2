#pragma once
// Per-joint torque rate limit (relative to the previous command) followed by saturation. Done in
// this order both hold: the rate step moves toward the previous value, which was inside the
// saturation band, so clamping afterwards cannot enlarge the step.
#include "control/controller/controller_types.hpp"

namespace ius::controller {

struct TorqueLimitResult {
  bool rate_limited = false;
  bool saturated = false;
};

TorqueLimitResult limitTorque(const JointVector& torque_max, double max_step,
                              const JointVector* previous, JointVector& tau);

}  // namespace ius::controller
