#include "control/controller/setpoint_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace ius::controller {
namespace {

void requireLimits(const std::string& name, const MotionLimits& limits) {
  auto check = [&](const char* field, double value) {
    if (!std::isfinite(value) || !(value > 0.0)) {
      throw SetpointConfigError("setpoint limits: " + name + "." + field + " = " +
                                std::to_string(value) + ", expected a finite value > 0");
    }
  };
  check("velocity", limits.velocity);
  check("acceleration", limits.acceleration);
  check("jerk", limits.jerk);
}

// Limits on the path parameter u in [0, 1] so that a channel moving by `delta` keeps its own.
void tighten(MotionLimits& u, const MotionLimits& channel, double delta) {
  if (delta <= 0.0) return;
  u.velocity = std::min(u.velocity, channel.velocity / delta);
  u.acceleration = std::min(u.acceleration, channel.acceleration / delta);
  u.jerk = std::min(u.jerk, channel.jerk / delta);
}

}  // namespace

const char* toString(PushResult result) {
  switch (result) {
    case PushResult::kOk:
      return "ok";
    case PushResult::kBufferFull:
      return "waypoint buffer full: nothing queued";
    case PushResult::kNonFinite:
      return "waypoint not finite";
    case PushResult::kBadSpeed:
      return "speed < 0";
    case PushResult::kBadRaster:
      return "raster needs line_count >= 1 and length, spacing >= 0";
  }
  return "unknown";
}

SetpointLimits setpointLimitsFromBoard(const board::Board& board) {
  SetpointLimits limits;
  const auto from = [](const board::MotionLimit& limit) {
    return MotionLimits{limit.velocity, limit.acceleration, limit.jerk};
  };
  limits.tangent = from(board.scan.tangent);
  limits.normal = from(board.scan.normal);
  limits.rotation = from(board.scan.rotation);
  limits.tangent.velocity = std::min(limits.tangent.velocity, board.limits.probe_speed_max_m_s);
  limits.normal.velocity = std::min(limits.normal.velocity, board.limits.probe_speed_max_m_s);
  return limits;
}

SetpointGenerator::SetpointGenerator(const SetpointLimits& limits) : limits_(limits) {
  requireLimits("tangent", limits.tangent);
  requireLimits("normal", limits.normal);
  requireLimits("rotation", limits.rotation);
}

void SetpointGenerator::reset(const Vector4& current) {
  queue_.clear();
  moving_ = false;
  segment_start_ = current;
  segment_delta_.setZero();
  segment_time_ = 0.0;
  final_target_ = current;
}

PushResult SetpointGenerator::validate(const Waypoint& waypoint) const {
  if (!waypoint.target.allFinite() || !std::isfinite(waypoint.tangent_speed)) {
    return PushResult::kNonFinite;
  }
  if (waypoint.tangent_speed < 0.0) return PushResult::kBadSpeed;
  return PushResult::kOk;
}

PushResult SetpointGenerator::push(const Waypoint& waypoint) {
  const PushResult valid = validate(waypoint);
  if (valid != PushResult::kOk) return valid;
  if (!queue_.push(waypoint)) return PushResult::kBufferFull;
  final_target_ = waypoint.target;
  return PushResult::kOk;
}

PushResult SetpointGenerator::pushApproach(const Vector2& s, double height, double speed_m_s,
                                           double psi_rad) {
  if (!s.allFinite() || !std::isfinite(height) || !std::isfinite(speed_m_s) ||
      std::isinf(psi_rad)) {
    return PushResult::kNonFinite;
  }
  if (speed_m_s < 0.0) return PushResult::kBadSpeed;
  if (queue_.free() < 3) return PushResult::kBufferFull;
  const Vector4 from = final_target_;
  const double travel_height = std::max(from(2), height);
  push({Vector4(from(0), from(1), travel_height, from(3)), 0.0});
  const double psi = std::isnan(psi_rad) ? from(3) : psi_rad;
  push({Vector4(s(0), s(1), travel_height, psi), speed_m_s});
  push({Vector4(s(0), s(1), height, psi), 0.0});
  return PushResult::kOk;
}

PushResult SetpointGenerator::pushDepth(double d) {
  Vector4 target = final_target_;
  target(2) = d;
  return push({target, 0.0});
}

PushResult SetpointGenerator::pushRaster(const RasterSpec& raster) {
  if (!raster.start.allFinite() || !std::isfinite(raster.direction_rad) ||
      !std::isfinite(raster.line_length_m) || !std::isfinite(raster.line_spacing_m) ||
      !std::isfinite(raster.speed_m_s)) {
    return PushResult::kNonFinite;
  }
  if (raster.speed_m_s < 0.0) return PushResult::kBadSpeed;
  if (raster.line_count < 1 || raster.line_length_m < 0.0 || raster.line_spacing_m < 0.0) {
    return PushResult::kBadRaster;
  }
  // Each line: its start, then its end.
  if (queue_.free() < 2 * static_cast<std::size_t>(raster.line_count)) {
    return PushResult::kBufferFull;
  }
  const Vector2 along(std::cos(raster.direction_rad), std::sin(raster.direction_rad));
  const Vector2 across(-along.y(), along.x());
  const double d = final_target_(2);
  const double psi = final_target_(3);
  for (int line = 0; line < raster.line_count; ++line) {
    const Vector2 base = raster.start + line * raster.line_spacing_m * across;
    const bool forward = line % 2 == 0;
    const Vector2 first = forward ? base : Vector2(base + raster.line_length_m * along);
    const Vector2 last = forward ? Vector2(base + raster.line_length_m * along) : base;
    push({Vector4(first.x(), first.y(), d, psi), raster.speed_m_s});
    push({Vector4(last.x(), last.y(), d, psi), raster.speed_m_s});
  }
  return PushResult::kOk;
}

void SetpointGenerator::startNextSegment() {
  Waypoint next;
  while (queue_.pop(next)) {
    const Vector4 delta = next.target - segment_start_;
    MotionLimits u{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
    MotionLimits tangent = limits_.tangent;
    if (next.tangent_speed > 0.0) tangent.velocity = std::min(tangent.velocity, next.tangent_speed);
    tighten(u, tangent, delta.head<2>().norm());
    tighten(u, limits_.normal, std::abs(delta(2)));
    tighten(u, limits_.rotation, std::abs(delta(3)));
    if (!std::isfinite(u.velocity)) {  // zero-length segment
      segment_start_ = next.target;
      continue;
    }
    profile_.plan(1.0, u);
    segment_delta_ = delta;
    segment_time_ = 0.0;
    moving_ = true;
    return;
  }
  moving_ = false;
  segment_delta_.setZero();
}

void SetpointGenerator::step(double dt, Setpoint& out) {
  if (!moving_) startNextSegment();
  if (moving_) {
    segment_time_ += dt;
    // Segments end at rest, so the time left over carries into the next one.
    while (moving_ && segment_time_ >= profile_.duration()) {
      const double left_over = segment_time_ - profile_.duration();
      segment_start_ += segment_delta_;
      startNextSegment();
      segment_time_ = moving_ ? left_over : 0.0;
    }
  }
  if (!moving_) {
    out.position = segment_start_;
    out.velocity.setZero();
    out.acceleration.setZero();
    out.jerk.setZero();
    return;
  }
  const MotionState u = profile_.evaluate(segment_time_);
  out.position = segment_start_ + u.position * segment_delta_;
  out.velocity = u.velocity * segment_delta_;
  out.acceleration = u.acceleration * segment_delta_;
  out.jerk = u.jerk * segment_delta_;
}

}  // namespace ius::controller
