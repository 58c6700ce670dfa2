#include "control/controller/jerk_limited_profile.hpp"

#include <cmath>

namespace ius::controller {
namespace {

bool usable(double limit) {
  return std::isfinite(limit) && limit > 0.0;
}

}  // namespace

bool JerkLimitedProfile::plan(double distance, const MotionLimits& limits) {
  if (!std::isfinite(distance) || distance < 0.0) return false;
  if (!usable(limits.velocity) || !usable(limits.acceleration) || !usable(limits.jerk)) {
    return false;
  }
  const double a = limits.acceleration;
  const double j = limits.jerk;
  // Distance of a rest -> v -> rest move without cruise: v * Ta(v), with Ta the time to reach v.
  auto ramp_time = [&](double v) {
    return v * j >= a * a ? v / a + a / j : 2.0 * std::sqrt(v / j);
  };
  double peak = limits.velocity;
  double cruise = 0.0;
  if (peak * ramp_time(peak) <= distance) {
    cruise = (distance - peak * ramp_time(peak)) / peak;
  } else {
    // The peak velocity is not reached: solve v * Ta(v) = distance for v.
    peak = 0.5 * a * (-a / j + std::sqrt(a * a / (j * j) + 4.0 * distance / a));
    if (peak * j < a * a) peak = std::cbrt(distance * distance * j / 4.0);
  }
  const bool reaches_acceleration = peak * j >= a * a;
  const double jerk_time = reaches_acceleration ? a / j : std::sqrt(peak / j);
  const double constant_time = reaches_acceleration ? peak / a - a / j : 0.0;
  phase_ = {jerk_time, constant_time, jerk_time, cruise, jerk_time, constant_time, jerk_time};
  if (distance == 0.0) phase_.fill(0.0);
  jerk_ = j;
  distance_ = distance;
  duration_ = 0.0;
  for (double d : phase_) duration_ += d;
  return true;
}

MotionState JerkLimitedProfile::evaluate(double t) const {
  MotionState s;
  if (t <= 0.0) return s;
  if (t >= duration_) {
    s.position = distance_;
    return s;
  }
  static constexpr std::array<double, 7> kJerkSign = {1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 1.0};
  double remaining = t;
  for (int i = 0; i < 7; ++i) {
    const double jerk = kJerkSign[i] * jerk_;
    const double dt = remaining < phase_[i] ? remaining : phase_[i];
    s.position += s.velocity * dt + 0.5 * s.acceleration * dt * dt + jerk * dt * dt * dt / 6.0;
    s.velocity += s.acceleration * dt + 0.5 * jerk * dt * dt;
    s.acceleration += jerk * dt;
    remaining -= dt;
    if (remaining <= 0.0) {
      s.jerk = jerk;
      break;
    }
  }
  return s;
}

}  // namespace ius::controller
