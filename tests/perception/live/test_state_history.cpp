// The live scan's pose lookup and move timing against analytic references:
//   - StateHistory::jointsAt on a joint trajectory linear in time, sampled at irregular 1 kHz-ish
//     times, reproduces q(t) to 1e-9 rad anywhere between samples; on a sinusoid it stays within
//     the linear-interpolation bound h^2/8 max|q''|; a gap above 50 ms, a time outside the
//     history and stale (not later) samples are refused;
//   - planMoveDuration gives a T that meets ius-control's move check (1.5 |dq|/T, 6 |dq|/T^2,
//     probe speed, each within 80 % of the board's watches) with the margin, and is the
//     shortest such T to the 10 ms rounding; the move line parses to the same joints and T.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"
#include "control/runtime/command_parser.hpp"
#include "control/safety/probe_speed_zone.hpp"
#include "perception/live/arm_motion.hpp"
#include "perception/live/state_history.hpp"

namespace {

using ius::model::JointVector;
using ius::perception::StateHistory;
using ius::perception::StateSample;

JointVector linearQ(double t) {
  JointVector a, b;
  a << 0.1, -0.4, 0.2, -1.8, 0.05, 1.6, 0.7;
  b << 0.3, -0.2, 0.15, 0.4, -0.5, 0.25, 1.1;  // rad/s
  return a + b * t;
}

StateSample sampleAt(double t, const JointVector& q) {
  StateSample s;
  s.t_s = t;
  s.q = q;
  return s;
}

ius::board::Board simBoard() {
  return ius::board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
}

}  // namespace

TEST_CASE("state history interpolates a linear joint trajectory exactly", "[live]") {
  StateHistory history(4096, 0.05);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(0.5e-3, 1.5e-3);
  double t = 10.0;
  for (int k = 0; k < 2000; ++k, t += jitter(rng)) REQUIRE(history.push(sampleAt(t, linearQ(t))));
  std::uniform_real_distribution<double> when(10.0, t - 1e-3);
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double at = when(rng);
    const auto q = history.jointsAt(at);
    REQUIRE(q);
    worst = std::max(worst, (*q - linearQ(at)).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-9);
  // A sample's own time gives the sample.
  CHECK((*history.jointsAt(10.0) - linearQ(10.0)).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("state history stays within the interpolation bound on a sinusoid", "[live]") {
  // q_i(t) = sin(w t + i): |q''| <= w^2, so linear interpolation over h errs at most h^2 w^2 / 8.
  const double w = 3.0, h = 0.004;
  StateHistory history(4096, 0.05);
  auto q_of = [&](double t) {
    JointVector q;
    for (int i = 0; i < 7; ++i) q[i] = std::sin(w * t + i);
    return q;
  };
  for (int k = 0; k <= 500; ++k) history.push(sampleAt(k * h, q_of(k * h)));
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double at = 0.0013 + k * 0.00099;
    worst = std::max(worst, (*history.jointsAt(at) - q_of(at)).cwiseAbs().maxCoeff());
  }
  CHECK(worst <= h * h * w * w / 8.0 + 1e-15);
  CHECK(worst > 0.1 * h * h * w * w / 8.0);  // the bound is tight, not vacuous
}

TEST_CASE("state history refuses a gap above 50 ms and times outside it", "[live]") {
  StateHistory history(16, 0.05);
  REQUIRE(history.push(sampleAt(1.000, linearQ(1.000))));
  REQUIRE(history.push(sampleAt(1.010, linearQ(1.010))));
  REQUIRE(history.push(sampleAt(1.070, linearQ(1.070))));  // 60 ms after the previous one
  REQUIRE(history.push(sampleAt(1.119, linearQ(1.119))));  // 49 ms: accepted
  CHECK(history.jointsAt(1.005));
  CHECK_FALSE(history.jointsAt(1.040));  // between 1.010 and 1.070
  CHECK(history.jointsAt(1.070));        // exactly a sample
  CHECK(history.jointsAt(1.100));
  CHECK_FALSE(history.jointsAt(0.999));
  CHECK_FALSE(history.jointsAt(1.120));
  // The same cycle polled twice, or an older one, is ignored.
  CHECK_FALSE(history.push(sampleAt(1.119, linearQ(0.0))));
  CHECK_FALSE(history.push(sampleAt(1.000, linearQ(0.0))));
  CHECK(history.size() == 4);
  // The capacity drops the oldest.
  for (int k = 1; k <= 20; ++k) history.push(sampleAt(1.119 + 0.001 * k, linearQ(1.119)));
  CHECK(history.size() == 16);
  CHECK_FALSE(history.jointsAt(1.005));
  CHECK_THROWS_WITH(StateHistory(1, 0.05), Catch::Contains("capacity = 1"));
  CHECK_THROWS_WITH(StateHistory(8, 0.0), Catch::Contains("max_gap_s"));
}

TEST_CASE("planned move durations pass the move check with the margin and are the shortest",
          "[live]") {
  // On the sim board (the free-space speed away from the phantom) and on it without the zone
  // (one probe-speed limit): within the margin of the monitor's limits everywhere; without the
  // zone also the shortest such T (with it the planners' clearance makes T longer on purpose).
  for (const bool zone : {true, false}) {
    ius::board::Board board = simBoard();
    board.limits.free_space.enabled = zone;
    const ius::model::Model robot = ius::model::buildModel(board);
    const ius::model::FrameIndex tcp = ius::model::frameIndex(robot, "probe_tcp");
    const ius::model::FrameIndex camera = ius::model::frameIndex(robot, "camera");
    REQUIRE(tcp >= 0);
    REQUIRE(camera >= 0);
    const ius::perception::MoveTiming timing;
    // The check's own terms, at duration T, as shares of the allowed (80 %) values: <= margin;
    // the probe speed against the monitor's limit at each place.
    auto worstShare = [&](const JointVector& from, const JointVector& to, double T) {
      const JointVector d = (to - from).cwiseAbs();
      double worst = 0.0;
      for (int i = 0; i < 7; ++i) {
        worst = std::max(worst, 1.5 * d[i] / T / (0.8 * board.limits.joints.velocity_max[i]));
        worst =
            std::max(worst, 6.0 * d[i] / (T * T) / (0.8 * board.limits.joints.braking_decel[i]));
      }
      ius::model::Data data;
      ius::model::Jacobian J;
      for (int k = 1; k < 400; ++k) {  // finer than the planner's 64 samples
        const double u = k / 400.0;
        const JointVector q = from + u * u * (3 - 2 * u) * (to - from);
        const JointVector qdot = 6 * u * (1 - u) / T * (to - from);
        ius::model::forwardKinematics(robot, data, q);
        ius::model::frameJacobian(robot, data, tcp, J);
        const Eigen::Vector3d tip = ius::model::framePose(robot, data, tcp).translation;
        const Eigen::Vector3d cam = ius::model::framePose(robot, data, camera).translation;
        const double limit = ius::safety::probeSpeedLimitAt(board.limits, tip, &cam);
        worst = std::max(worst, (J.topRows<3>() * qdot).norm() / (0.8 * limit));
      }
      return worst;
    };
    const ius::runtime::CommandLimits limits = ius::runtime::commandLimitsFromBoard(board);
    std::mt19937 rng(3);
    const JointVector posture = board.gains.nullspace.posture;
    for (int trial = 0; trial < 20; ++trial) {
      std::uniform_real_distribution<double> step(-0.6, 0.6);
      JointVector to = posture;
      for (int i = 0; i < 7; ++i) to[i] += step(rng) * (trial % 4 == 0 ? 0.05 : 1.0);
      const double T = ius::perception::planMoveDuration(robot, board.limits, posture, to, timing);
      INFO("zone " << zone << " trial " << trial << " T " << T);
      CHECK(worstShare(posture, to, T) <= timing.margin * 1.001);
      // 10 ms shorter breaks the margin (T is the exact bound rounded up to 10 ms).
      if (!zone && T > timing.min_duration_s + 0.01 - 1e-9)
        CHECK(worstShare(posture, to, T - 0.01) > timing.margin);
      const auto parsed =
          ius::runtime::parseCommand(ius::perception::moveJointsLine(to, T), limits);
      REQUIRE(parsed.command);
      CHECK(parsed.command->duration_s == Approx(T).epsilon(1e-9));
      for (int i = 0; i < 7; ++i)
        CHECK(parsed.command->joints_rad[i] == Approx(to[i]).margin(1e-8));
    }
  }
}
