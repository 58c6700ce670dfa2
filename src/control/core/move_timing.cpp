#include "control/core/move_timing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "control/safety/probe_speed_zone.hpp"

namespace ius::core {
namespace {

void requirePositive(double value, const std::string& field) {
  if (!(value > 0.0)) {
    throw std::invalid_argument("move timing: " + field + " = " + std::to_string(value) +
                                " must be > 0");
  }
}

}  // namespace

double planMoveDuration(const model::Model& robot, const board::Limits& limits,
                        const model::JointVector& from, const model::JointVector& to,
                        const MoveTiming& timing) {
  const double share = timing.check_fraction * timing.margin;
  const model::JointVector delta = to - from;
  double duration = timing.min_duration_s;
  for (int i = 0; i < 7; ++i) {
    const std::string joint = "limits.joints, joint " + std::to_string(i + 1);
    requirePositive(limits.joints.velocity_max[i], joint + " velocity_max");
    requirePositive(limits.joints.braking_decel[i], joint + " braking_decel");
    const double d = std::abs(delta[i]);
    duration = std::max(duration, 1.5 * d / (share * limits.joints.velocity_max[i]));
    duration = std::max(duration, std::sqrt(6.0 * d / (share * limits.joints.braking_decel[i])));
  }
  requirePositive(limits.probe_speed_max_m_s, "limits.probe_speed_max_m_s");
  // The probe's speed scales with 1/T and its path does not depend on T: each sample's speed
  // over a unit-time move against the limit at its place (safety::sampledPathLimit) gives the
  // bound.
  const model::FrameIndex tcp = model::frameIndex(robot, "probe_tcp");
  const model::FrameIndex camera = model::frameIndex(robot, "camera");
  if (tcp >= 0) {
    // Four samples to each of the check's (k/16), at its neighbour spacing.
    constexpr int kSamples = 64;
    constexpr int kCheckStride = 4;
    model::Data data;
    model::Jacobian jacobian;
    std::array<Eigen::Vector3d, kSamples + 1> tip, camera_position;
    std::array<double, kSamples + 1> unit_speed{};
    for (int k = 0; k <= kSamples; ++k) {
      const double u = static_cast<double>(k) / kSamples;
      const model::JointVector q = from + (u * u * (3.0 - 2.0 * u)) * delta;
      const model::JointVector qdot = (6.0 * u * (1.0 - u)) * delta;
      model::forwardKinematics(robot, data, q);
      model::frameJacobian(robot, data, tcp, jacobian);
      tip[k] = model::framePose(robot, data, tcp).translation;
      camera_position[k] = camera >= 0 ? model::framePose(robot, data, camera).translation : tip[k];
      unit_speed[k] = (jacobian.topRows<3>() * qdot).norm();
    }
    for (int k = 1; k < kSamples; ++k) {
      const double limit = safety::sampledPathLimit(limits, tip.data(), camera_position.data(),
                                                    kSamples + 1, k, kCheckStride);
      duration = std::max(duration, unit_speed[k] / (share * limit));
    }
  }
  return std::ceil(duration * 100.0 - 1e-9) / 100.0;
}

std::string moveJointsLine(const model::JointVector& q, double duration_s) {
  std::string line = "move_joints";
  char number[32];
  for (int i = 0; i < 7; ++i) {
    std::snprintf(number, sizeof number, " %.9g", q[i]);
    line += number;
  }
  std::snprintf(number, sizeof number, " %.6g", duration_s);
  return line + number;
}

}  // namespace ius::core
