#include "perception/live/arm_motion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "perception/live/live_error.hpp"

namespace ius::perception {
namespace {

double wallNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

StateSample toStateSample(const ipc::RobotStateSample& s, double t_s, double rate_hz) {
  StateSample out;
  out.t_s = t_s;
  out.control_s = static_cast<double>(s.cycle) / rate_hz;
  for (int i = 0; i < 7; ++i) {
    out.q[i] = s.q[i];
    out.qdot[i] = s.qdot[i];
  }
  return out;
}

}  // namespace

ArmMotion::ArmMotion(RobotLink& link, StateHistory& history, const board::Board& board,
                     const model::Model& robot, RestOptions rest, MoveTiming timing)
    : link_(link), history_(history), board_(board), robot_(robot), rest_(rest), timing_(timing) {}

StateSample ArmMotion::poll() {
  const double now = wallNowS();
  if (last_new_wall_s_ < 0.0) last_new_wall_s_ = now;
  if (const auto sample = link_.latest()) {
    if ((sample->flags & ipc::RobotStateSample::kSafetyStop) != 0) {
      std::string status;
      try {
        status = ": " + link_.command("status");  // names the monitor's state
      } catch (const std::exception&) {
      }
      throw RobotLinkError("ius-control reports a safety stop (robot-state flags " +
                           std::to_string(sample->flags) + ")" + status);
    }
    if (history_.push(toStateSample(*sample, link_.sampleTime(*sample), board_.control.rate_hz)))
      last_new_wall_s_ = now;
  }
  if (now - last_new_wall_s_ > link_.staleAfterWallS()) {
    throw RobotLinkError("robot-state channel: no new sample for " +
                         std::to_string(link_.staleAfterWallS()) +
                         " s of wall time (ius-control lost?)");
  }
  return history_.newest().value_or(StateSample{});
}

StateSample ArmMotion::waitForFirstSample() {
  for (;;) {
    const StateSample s = poll();
    if (history_.newest()) return s;
    link_.advance(link_.pollStep());
  }
}

void ArmMotion::dwell(double dt_s) {
  const double end = waitForFirstSample().t_s + dt_s;
  while (poll().t_s < end) link_.advance(std::min(link_.pollStep(), dt_s));
}

MoveRecord ArmMotion::moveTo(const model::JointVector& target) {
  const StateSample now = waitForFirstSample();
  MoveRecord record;
  record.duration_s = planMoveDuration(robot_, board_.limits, now.q, target, timing_);
  record.reply = link_.command(moveJointsLine(target, record.duration_s));
  if (record.reply.rfind("ok", 0) != 0) {
    throw std::runtime_error("ius-control refused the move: " + record.reply);
  }
  record.start_s = poll().control_s;
  try {
    record.rest_s = waitForRest(target, record.start_s, record.duration_s);
  } catch (...) {
    try {
      link_.command("hold");  // never leave the arm moving
    } catch (...) {
    }
    throw;
  }
  return record;
}

double ArmMotion::waitForRest(const model::JointVector& target, double start_s, double duration_s) {
  const double deadline = start_s + duration_s + rest_.settle_timeout_s;
  double resting_since = -1.0;
  for (;;) {
    link_.advance(link_.pollStep());
    const StateSample s = poll();
    const bool after_move = s.control_s >= start_s + duration_s;
    const bool resting = s.qdot.cwiseAbs().maxCoeff() < rest_.rest_speed_rad_s &&
                         (s.q - target).cwiseAbs().maxCoeff() < rest_.rest_error_rad;
    if (after_move && resting) {
      if (resting_since < 0.0) resting_since = s.control_s;
      if (s.control_s - resting_since >= rest_.rest_hold_s) return s.control_s;
    } else {
      resting_since = -1.0;
    }
    if (s.control_s > deadline) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "the arm did not come to rest within %.2f s after the %.2f s move (max "
                    "|qdot| %.4f rad/s, max |q - target| %.4f rad)",
                    rest_.settle_timeout_s, duration_s, s.qdot.cwiseAbs().maxCoeff(),
                    (s.q - target).cwiseAbs().maxCoeff());
      throw RobotLinkError(text);
    }
  }
}

}  // namespace ius::perception
