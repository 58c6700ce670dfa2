#pragma once
// Rest-to-rest motion over a distance with bounded velocity, acceleration and jerk: the
// seven-phase "double S" profile (jerk +j, 0, -j, cruise, -j, 0, +j). Closed form, no iteration.
#include <array>

namespace ius::controller {

struct MotionLimits {
  double velocity = 0.0;
  double acceleration = 0.0;
  double jerk = 0.0;
};

struct MotionState {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
  double jerk = 0.0;
};

class JerkLimitedProfile {
 public:
  // Returns false (profile unchanged) if distance < 0 or a limit is not finite and > 0.
  bool plan(double distance, const MotionLimits& limits);
  double duration() const { return duration_; }
  double distance() const { return distance_; }
  // State at time t; before 0 at rest at 0, after duration() at rest at distance().
  MotionState evaluate(double t) const;

 private:
  std::array<double, 7> phase_{};  // phase durations
  double jerk_ = 0.0;
  double duration_ = 0.0;
  double distance_ = 0.0;
};

}  // namespace ius::controller
