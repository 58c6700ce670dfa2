// Issue 13 item 2: the `path` command in the closed loop of the control core ius-control runs
// (ClosedLoopRig: MuJoCo plant, Winkler tissue on the plane phantom, ControlCore::apply/step).
// `path` is refused before contact, then appends straight in-contact segments through its points
// at the current d and psi: rho_d passes through every point at the commanded speed, the probe
// follows, pendingWaypoints() counts the segments down to 0, and a path that does not fit in the
// free waypoints is refused as a whole with the numbers. And the chain the procedure runs: a
// coverage pattern planned over a 40 x 60 mm region (src/control/scan_plan), sent as the `path`
// lines the parser reads, swept by the probe's footprint: >= 99 % of the region.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <catch2/catch.hpp>

#include "control/runtime/command_parser.hpp"
#include "control/scan_plan/coverage_map.hpp"
#include "control/scan_plan/scan_pattern.hpp"
#include "sim/procedure/closed_loop_rig.hpp"

using ius::procedure::ClosedLoopRig;
using ius::procedure::RigOptions;
using ius::runtime::Command;
using ius::runtime::CommandType;
using ius::runtime::Refusal;
using ius::sim::TraceRow;

namespace {

Command pathCommand(double speed, const std::vector<Eigen::Vector2d>& points) {
  Command command;
  command.type = CommandType::kPath;
  command.path.speed_m_s = speed;
  command.path.count = static_cast<int>(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    command.path.s1_m[i] = points[i].x();
    command.path.s2_m[i] = points[i].y();
  }
  return command;
}

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

TEST_CASE("path command queues in-contact segments through its points in the closed loop") {
  RigOptions options;
  options.start_height_m = 0.005;  // tared more than 3 mm clear
  ClosedLoopRig rig(options);

  // Before contact: refused, nothing queued.
  const Eigen::Vector2d s0 = rig.start().head<2>();
  const std::vector<Eigen::Vector2d> square = {s0 + Eigen::Vector2d(0.01, 0.0),
                                               s0 + Eigen::Vector2d(0.01, 0.006),
                                               s0 + Eigen::Vector2d(0.0, 0.006), s0};
  auto refused = rig.command(pathCommand(0.01, square));
  CHECK(refused.refusal == Refusal::kNotInContactMode);
  CHECK(ius::runtime::describeCommandResult(refused) ==
        "error path: mode = not in contact: send contact before path");
  CHECK(rig.core().pendingWaypoints() == 0);

  REQUIRE(rig.contact(-0.001).refusal == Refusal::kNone);
  auto& loop = rig.loop();
  loop.runFor(4.0, [&](const TraceRow&) { return rig.setpoints().idle(); });
  loop.runFor(0.5);
  CHECK(rig.core().pendingWaypoints() == 0);
  const Eigen::Vector4d before = rig.core().setpoint().position;
  loop.clearTrace();

  const auto applied = rig.command(pathCommand(0.01, square));
  INFO(ius::runtime::describeCommandResult(applied));
  REQUIRE(applied.refusal == Refusal::kNone);
  CHECK(ius::runtime::describeCommandResult(applied) ==
        "ok path " + std::to_string(applied.sequence));
  CHECK(rig.core().mode() == CommandType::kContact);  // path is no mode of its own
  CHECK(rig.core().pendingWaypoints() == 4);
  loop.run(1);
  CHECK(rig.core().pendingWaypoints() == 4);  // 3 queued + the one under way

  // Run to the end, watching the count go down one segment at a time. (In one run() call:
  // LockstepLoop::run reserves the trace per call, so run(1) loops are quadratic.)
  std::size_t last = 4;
  bool monotonic = true;
  loop.runFor(40.0, [&](const TraceRow&) {
    const std::size_t now = rig.core().pendingWaypoints();
    monotonic = monotonic && now <= last && last - now <= 1;
    last = now;
    return now == 0;
  });
  CHECK(last == 0);
  CHECK(monotonic);
  CHECK(rig.setpoints().idle());
  loop.runFor(0.3);
  const std::vector<TraceRow>& trace = loop.trace();
  REQUIRE(trace.size() > 1000);

  // rho_d passes through every point, at the d and psi it had, never faster than the speed.
  for (std::size_t i = 0; i < square.size(); ++i) {
    double closest = 1.0;
    for (const TraceRow& row : trace) {
      closest = std::min(closest, (row.rho_desired.head<2>() - square[i]).norm());
    }
    INFO("point " << i);
    CHECK(closest < 1e-6);
  }
  double max_speed = 0.0, max_off_path = 0.0, sum_error2 = 0.0;
  bool intervened = false;
  for (std::size_t k = 0; k < trace.size(); ++k) {
    const TraceRow& row = trace[k];
    CHECK(row.rho_desired[2] == Approx(before[2]).margin(1e-12));
    CHECK(row.rho_desired[3] == Approx(before[3]).margin(1e-12));
    if (k > 0) {
      const double dt = row.time_s - trace[k - 1].time_s;
      max_speed = std::max(
          max_speed, (row.rho_desired.head<2>() - trace[k - 1].rho_desired.head<2>()).norm() / dt);
    }
    // The probe's own (s1, s2) against the square's sides.
    double off = 1.0;
    Eigen::Vector2d from = s0;
    for (const Eigen::Vector2d& to : square) {
      off = std::min(off, distanceToSegment(row.rho.head<2>(), from, to));
      from = to;
    }
    max_off_path = std::max(max_off_path, off);
    sum_error2 += (row.rho.head<2>() - row.rho_desired.head<2>()).squaredNorm();
    intervened = intervened || row.status != 0;
  }
  const double rms_error = std::sqrt(sum_error2 / trace.size());
  const Eigen::Vector2d end = trace.back().rho.head<2>();
  std::cout << "[path] 4 segments, " << trace.size() << " cycles: rho_d peak speed "
            << max_speed * 1e3 << " mm/s, probe off the path max " << max_off_path * 1e3
            << " mm, |rho - rho_d| RMS " << rms_error * 1e3 << " mm, end error "
            << (end - s0).norm() * 1e3 << " mm\n";
  CHECK_FALSE(intervened);
  CHECK(max_speed <= 0.01 * 1.001);
  CHECK(max_speed >= 0.009);  // the 10 mm side reaches the commanded speed
  CHECK(max_off_path < 0.5e-3);
  CHECK(rms_error < 0.5e-3);
  CHECK((end - s0).norm() < 0.3e-3);

  // All or none: five paths of 24 fill 120 of the 128 waypoints, the sixth does not fit.
  std::vector<Eigen::Vector2d> small;
  for (int i = 0; i < 24; ++i) small.push_back(s0 + Eigen::Vector2d(1e-4 * (i % 2), 0.0));
  for (int k = 0; k < 5; ++k)
    REQUIRE(rig.command(pathCommand(0.01, small)).refusal == Refusal::kNone);
  CHECK(rig.core().pendingWaypoints() == 120);
  const auto full = rig.command(pathCommand(0.01, small));
  CHECK(full.refusal == Refusal::kWaypointsFull);
  CHECK(ius::runtime::describeCommandResult(full) ==
        "error path: points = 24 do not fit: 8 of 128 waypoints free");
  CHECK(rig.core().pendingWaypoints() == 120);
  CHECK(rig.setpoints().queued() == 120);
}

TEST_CASE("planned coverage pattern sent as path lines covers its region in the closed loop") {
  RigOptions options;
  options.start_height_m = 0.005;
  ClosedLoopRig rig(options);
  REQUIRE(rig.contact(-0.001).refusal == Refusal::kNone);
  auto& loop = rig.loop();
  loop.runFor(4.0, [&](const TraceRow&) { return rig.setpoints().idle(); });
  loop.runFor(0.5);
  loop.clearTrace();

  namespace plan = ius::scan_plan;
  const Eigen::Vector4d start = rig.core().setpoint().position;
  const plan::ChartRegion region = plan::ChartRegion::rectangle(start[0] - 0.02, start[1] - 0.03,
                                                                start[0] + 0.02, start[1] + 0.03);
  plan::PatternSpec spec = plan::patternSpecFromBoard(rig.board());
  spec.overlap = 0.2;
  spec.speed_m_s = 0.01;
  // `path` keeps the probe's psi: the lines go across its lateral axis as it is.
  const plan::ScanPattern pattern =
      plan::planCoverage(region, spec, plan::lineDirectionForPsi(start[3]));
  const auto limits = ius::runtime::commandLimitsFromBoard(rig.board());
  for (const std::string& line : plan::pathCommandLines(pattern)) {
    const auto parse = ius::runtime::parseCommand(line, limits);
    INFO(line << ": " << parse.error);
    REQUIRE(parse.command.has_value());
    const auto result = rig.command(*parse.command);
    INFO(ius::runtime::describeCommandResult(result));
    REQUIRE(result.refusal == Refusal::kNone);
  }
  loop.runFor(60.0, [&](const TraceRow&) { return rig.core().pendingWaypoints() == 0; });
  CHECK(rig.core().pendingWaypoints() == 0);

  plan::CoverageMap map(region, 0.0005, plan::footprintFromBoard(rig.board()));
  bool intervened = false;
  for (const TraceRow& row : loop.trace()) {
    intervened = intervened || row.status != 0;
    // The probe's own (s1, s2); its lateral axis at -psi_d (it tracks psi_d to < 1 deg).
    if (row.monitored_force > 0.1) {
      map.addPose(row.rho[0], row.rho[1], -row.rho_desired[3]);
    } else {
      map.endStroke();
    }
  }
  std::cout << "[path] coverage pattern: " << pattern.lines << " lines at " << pattern.direction_rad
            << " rad, " << pattern.waypoints.size() << " waypoints, " << pattern.length_m * 1e3
            << " mm, " << loop.trace().size() * loop.period() << " s: coverage "
            << map.coveragePct() << " % of the 40 x 60 mm region\n";
  CHECK_FALSE(intervened);
  CHECK(map.coveragePct() >= 99.0);
}
