// Issue 3 item 8: the control core ius-control runs (ControlCore::step: setpoints, impedance
// controller, F/T tare and compensation, safety monitor) in closed loop with the MuJoCo plant and
// the Winkler tissue, on the plane, the sphere cap and the brain dome; the operator's commands go
// through ControlCore::apply. Each rig starts as ius-control does, latched `restarted`, and is
// brought up by a reset with the F/T tared out of contact.
//
#include <algorithm>
#include <cmath>
#include <iostream>

#include <catch2/catch.hpp>

#include "sim/procedure/closed_loop_rig.hpp"

using ius::procedure::ClosedLoopRig;
using ius::procedure::Phantom;
using ius::procedure::RigOptions;
using ius::runtime::Refusal;
using ius::sim::TraceRow;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

void printEvents(const ius::safety::EventLog& log) {
  for (std::size_t i = 0; i < log.size(); ++i) {
    const auto& e = log[i];
    if (e.reaction == ius::safety::Reaction::kWarn) continue;
    std::cout << "    safety event at cycle " << e.cycle << ": " << ius::safety::toString(e.watch)
              << " -> " << ius::safety::toString(e.reaction) << ", value " << e.value << ", limit "
              << e.limit << "\n";
  }
}

// The force along the true surface normal under the probe.
double normalForce(ClosedLoopRig& rig, const TraceRow& row) {
  return row.force.dot(rig.truthPoint(row.tcp).normal);
}

// Runs until the setpoint generator is idle, plus `settle` seconds; at most `limit` seconds.
void runUntilIdle(ClosedLoopRig& rig, double settle, double limit) {
  auto& loop = rig.loop();
  const std::int64_t max_cycles = std::llround(limit / loop.period());
  std::int64_t run = 0;
  while (!rig.setpoints().idle() && run < max_cycles) run += loop.run(1);
  loop.runFor(settle);
}

// The equilibrium of the controller's distance spring and the tissue: K_d (d - d_d) = F_t(d).
double seriesPrediction(ClosedLoopRig& rig, const Eigen::Isometry3d& tcp, double d_desired) {
  const double k_d = rig.controllerModel().surface_stiffness[2];
  double lo = d_desired, hi = 0.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (k_d * (mid - d_desired) - rig.tissueForceAt(tcp, mid) > 0.0 ? hi : lo) = mid;
  }
  return rig.tissueForceAt(tcp, 0.5 * (lo + hi));
}

RigOptions rigOptions(Phantom phantom, double start_height_m) {
  RigOptions options;
  options.phantom = phantom;
  options.start_height_m = start_height_m;
  return options;
}

// A command the rig must apply (its refusal named on failure).
void requireApplied(const ius::runtime::CommandResult& result) {
  INFO(ius::runtime::describeCommandResult(result));
  REQUIRE(result.refusal == Refusal::kNone);
}

bool safetyIntervened(const std::vector<TraceRow>& trace) {
  return std::any_of(trace.begin(), trace.end(), [](const TraceRow& r) { return r.status != 0; });
}

// (a) and (b): ramp d_d from 5 mm above the surface to 4 mm into it, then hold for 1 s.
void approachAndHold(Phantom phantom) {
  ClosedLoopRig rig(rigOptions(phantom, 0.005));
  const double d_hold = -0.004;
  requireApplied(rig.contact(d_hold));
  runUntilIdle(rig, 1.0, 4.0);
  const auto& trace = rig.loop().trace();
  REQUIRE(trace.size() > 2000);
  if (safetyIntervened(trace)) printEvents(rig.safetyData().log);
  CHECK_FALSE(safetyIntervened(trace));

  // (a) No force before contact; while d_d ramps, the force grows with the penetration
  // (mean force per 0.4 mm bin of true penetration strictly increasing up to 2 mm).
  std::array<double, 5> bin_sum{}, bin_count{};
  double max_force_free = 0.0;
  for (const TraceRow& row : trace) {
    const double d = rig.truthPoint(row.tcp).signed_distance;
    const double f = normalForce(rig, row);
    if (d > 0.002) max_force_free = std::max(max_force_free, std::abs(f));
    const int bin = static_cast<int>(std::floor(-d / 0.0004));
    if (bin >= 0 && bin < 5) {
      bin_sum[bin] += f;
      bin_count[bin] += 1;
    }
  }
  CHECK(max_force_free == 0.0);
  for (int b = 1; b < 5; ++b) {
    INFO("penetration bin " << b << " (" << 0.4 * b << " mm)");
    REQUIRE(bin_count[b] > 0);
    REQUIRE(bin_count[b - 1] > 0);
    CHECK(bin_sum[b] / bin_count[b] > bin_sum[b - 1] / bin_count[b - 1]);
  }

  // (b) Hold: the mean force over the last 0.5 s against the series spring.
  double mean = 0.0;
  const std::size_t window = 500;
  for (std::size_t i = trace.size() - window; i < trace.size(); ++i) {
    mean += normalForce(rig, trace[i]) / window;
  }
  const double predicted = seriesPrediction(rig, rig.plant().state().probe_tcp, d_hold);
  std::cout << "[closed loop] hold on " << toString(phantom) << ": force " << mean
            << " N, series prediction " << predicted << " N, ratio " << mean / predicted << "\n";
  CHECK(predicted > 0.3);
  CHECK(mean == Approx(predicted).epsilon(0.10));
}

struct ScanFigures {
  double d_error_rms = 0.0;
  double alignment_rms_deg = 0.0;
  double max_torque_step = 0.0;
  double path_length = 0.0;
  bool safety_intervened = false;
};

// (c): contact at d_d = -1 mm, then a raster of two 20 mm lines 4 mm apart at 10 mm/s. The
// probe starts 5 mm above the surface: the core tares the F/T only more than 3 mm clear of it.
ScanFigures rasterScan(Phantom phantom) {
  ClosedLoopRig rig(rigOptions(phantom, 0.005));
  requireApplied(rig.contact(-0.001));
  runUntilIdle(rig, 0.5, 3.0);
  rig.loop().clearTrace();

  ius::runtime::RasterPattern raster;  // along s1, the second line 4 mm over in s2
  raster.s1_start_m = rig.start()[0];
  raster.s2_start_m = rig.start()[1];
  raster.length_m = 0.02;
  raster.width_m = 0.004;
  raster.spacing_m = 0.004;
  raster.speed_m_s = 0.01;
  requireApplied(rig.raster(raster));
  runUntilIdle(rig, 0.0, 8.0);
  const auto& trace = rig.loop().trace();
  REQUIRE(trace.size() > 1000);

  ScanFigures figures;
  double sum_d = 0.0, sum_a = 0.0;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const TraceRow& row = trace[i];
    const auto point = rig.truthPoint(row.tcp);
    const double error = point.signed_distance - row.rho_desired[2];
    sum_d += error * error;
    const double angle = std::acos(std::clamp(-row.tcp_axis.dot(point.normal), -1.0, 1.0));
    sum_a += angle * angle;
    if (i > 0) {
      figures.max_torque_step =
          std::max(figures.max_torque_step, (row.tau - trace[i - 1].tau).cwiseAbs().maxCoeff());
      figures.path_length += (row.tcp - trace[i - 1].tcp).norm();
    }
  }
  figures.d_error_rms = std::sqrt(sum_d / trace.size());
  figures.alignment_rms_deg = std::sqrt(sum_a / trace.size()) * kRadToDeg;
  figures.safety_intervened = safetyIntervened(trace);
  std::cout << "[closed loop] raster on " << toString(phantom) << ": |d - d_d| RMS "
            << figures.d_error_rms * 1e3 << " mm, alignment RMS " << figures.alignment_rms_deg
            << " deg, max one-cycle torque change " << figures.max_torque_step << " Nm, path "
            << figures.path_length * 1e3 << " mm\n";
  if (figures.safety_intervened) printEvents(rig.safetyData().log);
  return figures;
}

void checkScan(const ScanFigures& f) {
  CHECK_FALSE(f.safety_intervened);
  CHECK(f.path_length > 0.04);  // both lines and the step between them
  CHECK(f.path_length < 0.06);  // and no chatter on top
  CHECK(f.d_error_rms <= 0.5e-3);
  CHECK(f.alignment_rms_deg <= 2.0);
}

// (d): contact at d_d = -4 mm, then d_d towards -40 mm until the monitor retreats. On the
// dome's crown the face touches only in part: at the board's 300 N/m (full face) the 12 mm
// penetration limit fires first, at ~2.7 N. This case tests the force watch, so the tissue is
// set to the stiff end of 10 wt% gelatine (500 N/m over the face).
void pushPastForceLimit(Phantom phantom) {
  RigOptions options = rigOptions(phantom, 0.005);  // tared more than 3 mm clear
  options.adjust_board = [](ius::board::Board& board) {
    board.plant->tissue.winkler_modulus_n_per_m3 = 500.0 / (0.040 * 0.012);
  };
  ClosedLoopRig rig(options);
  const double limit = rig.board().limits.force.contact_limit_n;
  requireApplied(rig.contact(-0.004));
  runUntilIdle(rig, 0.3, 3.0);
  requireApplied(rig.contact(-0.04));
  const int retreat = static_cast<int>(ius::safety::SafetyState::kRetreat);
  rig.loop().runFor(8.0, [&](const TraceRow& row) { return row.status == retreat; });
  rig.loop().runFor(0.5);  // the retreat itself
  const auto& trace = rig.loop().trace();

  std::int64_t first_over = -1, first_retreat = -1;
  double peak = 0.0;
  for (const TraceRow& row : trace) {
    if (first_over < 0 && row.monitored_force > limit) first_over = row.cycle;
    if (first_retreat < 0 && row.status == retreat) first_retreat = row.cycle;
    peak = std::max(peak, row.force.norm());
  }
  std::cout << "[closed loop] force limit on " << toString(phantom)
            << ": monitored force over the limit at cycle " << first_over << ", retreat at cycle "
            << first_retreat << ", peak true force " << peak << " N (limit " << limit << " N)\n";
  printEvents(rig.safetyData().log);
  REQUIRE(first_retreat >= 0);
  REQUIRE(first_over >= 0);
  CHECK(first_retreat - first_over <= 2);
  CHECK(peak <= 1.1 * limit);
  CHECK(trace.back().force.norm() < 0.5 * limit);  // the probe came (nearly) off the tissue
}

}  // namespace

TEST_CASE("The rig starts latched restarted and a reset with an out-of-contact tare brings it up",
          "[closed_loop]") {
  RigOptions options = rigOptions(Phantom::kPlane, 0.005);
  options.bring_up = false;
  ClosedLoopRig rig(options);
  // As ius-control after a start: drives disabled, brakes on, every motion refused.
  CHECK(rig.core().restarted());
  CHECK(rig.contact(-0.001).refusal == Refusal::kRestarted);
  rig.loop().runFor(0.1);
  CHECK(rig.plant().brakesEngaged());
  CHECK(rig.loop().trace().back().tau == ius::sim::JointVector::Zero());

  rig.bringUp();
  CHECK_FALSE(rig.core().restarted());
  CHECK(rig.core().tare() == ius::core::TareState::kVerified);
  CHECK(rig.output().torque_enabled);
  CHECK(rig.io().drivesEnabled());
  CHECK(rig.bringUpCycles() < 10);  // the reset, the enable, the tare at rest
  rig.loop().runFor(0.2);
  CHECK_FALSE(rig.plant().brakesEngaged());
  CHECK_FALSE(safetyIntervened(rig.loop().trace()));
  // The tare took the probe's weight and the sensor's zero out of the reading, as the ATI
  // driver's tare does: what is left out of contact is the sensor noise (0.02 N).
  CHECK(rig.io().tareOffset().head<3>().norm() > 1.0);
  CHECK(std::abs(rig.output().normal_force_n) < 0.1);
  CHECK(rig.loop().trace().back().force.norm() == 0.0);
}

TEST_CASE("(a, b) Plane: approach, contact by ramping d_d, hold at the series stiffness",
          "[closed_loop]") {
  approachAndHold(Phantom::kPlane);
}

TEST_CASE("(a, b) Sphere: approach, contact by ramping d_d, hold at the series stiffness",
          "[closed_loop]") {
  approachAndHold(Phantom::kSphere);
}

TEST_CASE("(a, b) Dome: approach, contact by ramping d_d, hold at the series stiffness",
          "[closed_loop]") {
  approachAndHold(Phantom::kDome);
}

TEST_CASE("(c) Plane: raster at 10 mm/s tracks d and the normal", "[closed_loop]") {
  checkScan(rasterScan(Phantom::kPlane));
}

TEST_CASE("(c) Sphere: raster at 10 mm/s tracks d and the normal", "[closed_loop]") {
  checkScan(rasterScan(Phantom::kSphere));
}

TEST_CASE("(c) Dome: raster at 10 mm/s, no torque step at edges compared with the plane",
          "[closed_loop]") {
  const ScanFigures plane = rasterScan(Phantom::kPlane);
  const ScanFigures dome = rasterScan(Phantom::kDome);
  checkScan(dome);
  CHECK(dome.max_torque_step <= 2.0 * plane.max_torque_step);
}

TEST_CASE("(d) Plane: past the force limit the monitor retreats within 2 cycles", "[closed_loop]") {
  pushPastForceLimit(Phantom::kPlane);
}

TEST_CASE("(d) Dome: past the force limit the monitor retreats within 2 cycles", "[closed_loop]") {
  pushPastForceLimit(Phantom::kDome);
}
