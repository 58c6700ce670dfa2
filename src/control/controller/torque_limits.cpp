#include "control/controller/torque_limits.hpp"

#include <algorithm>

namespace ius::controller {

TorqueLimitResult limitTorque(const JointVector& torque_max, double max_step,
                              const JointVector* previous, JointVector& tau) {
  TorqueLimitResult result;
  for (int i = 0; i < kDof; ++i) {
    double value = tau(i);
    if (previous != nullptr) {
      const double low = (*previous)(i)-max_step;
      const double high = (*previous)(i) + max_step;
      if (value < low || value > high) result.rate_limited = true;
      value = std::clamp(value, low, high);
    }
    if (value < -torque_max(i) || value > torque_max(i)) result.saturated = true;
    tau(i) = std::clamp(value, -torque_max(i), torque_max(i));
  }
  return result;
}

}  // namespace ius::controller
