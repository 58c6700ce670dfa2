// ius-demo: the most complete closed loop the project has, on the simulated board.
// ius-control's control core (ControlCore::step: surface query, setpoints, surface impedance
// controller, F/T tare and compensation, safety monitor) closes the loop over the MuJoCo plant
// with Winkler tissue, in lockstep at the board's rate: reset, contact by ramping d_d, hold,
// then a short raster at 10 mm/s, on the plane and on the brain-like dome. It prints the
// figures the control-core issue asks for.
// Then the same system as deployed: ius-sim and ius-control as separate processes over the
// virtual CAN buses, lockstep on the simulated clock; hold, then contact on the dome.
//   ius-demo [--board DIR] [--bin-dir DIR] [--depth-mm MM]
// --bin-dir: where ius-sim and ius-control are (default: this build's, or installed, the ones
// beside ius-demo); --board: $IUS_BOARD, else the build tree's boards/sim or /etc/ius/boards/sim.
// Exit status: 0 only when every bound of the verdict holds (each failed bound is printed with
// its figure), 1 when one fails or a process fails, 2 for bad arguments.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "board/board.hpp"
#include "common/board_path.hpp"
#include "common/command_line.hpp"
#include "orchestrator/hold_contact_run.hpp"
#include "sim/procedure/closed_loop_rig.hpp"

namespace {

using ius::procedure::ClosedLoopRig;
using ius::procedure::Phantom;
using ius::procedure::RigOptions;

// A hold force below this is the probe barely touching (0.039 N on the dome at 1 mm), not an
// ultrasound contact: the bound that makes "in contact" mean something. 0.1 N is five times the
// F/T noise (0.02 N) with the face loaded; at the default 2 mm the dome holds about 0.15 N.
constexpr double kMinHoldForceN = 0.1;

// Each bound of the verdict that failed, as "<what>: <figure> <relation> <bound>".
class Verdict {
 public:
  void require(bool holds, const std::string& what, double figure, const char* relation,
               double bound, const char* unit, const char* bound_note = "") {
    if (holds) return;
    char line[256];
    std::snprintf(line, sizeof(line), "%s: %.4g %s %s %.4g %s%s", what.c_str(), figure, unit,
                  relation, bound, unit, bound_note);
    failed_.emplace_back(line);
  }
  bool ok() const { return failed_.empty(); }
  void print(const char* part) const {
    std::printf("%s %s\n", part, ok() ? "within the bounds" : "OUT of bounds:");
    for (const auto& line : failed_) std::printf("  FAILED %s\n", line.c_str());
  }

 private:
  std::vector<std::string> failed_;
};

struct Figures {
  double hold_force_n = 0.0;
  double d_error_rms_mm = 0.0;     // |d - d_d|: includes the deflection F_n / K_d
  double d_eq_error_rms_mm = 0.0;  // |d - d_eq|: the impedance's tracking error
  double alignment_rms_deg = 0.0;
  double max_torque_step_nm = 0.0;
  double peak_force_n = 0.0;
  double path_mm = 0.0;
  int safety_events = 0;
};

void runUntilIdle(ClosedLoopRig& rig, double settle_s, double limit_s) {
  auto& loop = rig.loop();
  const auto max_cycles = static_cast<std::int64_t>(limit_s / loop.period());
  std::int64_t cycles = 0;
  while (!rig.setpoints().idle() && cycles < max_cycles) cycles += loop.run(1);
  loop.runFor(settle_s);
}

// A command the procedure needs applied: a refusal ends the demo naming it.
void requireApplied(const ius::runtime::CommandResult& result) {
  if (result.refusal != ius::runtime::Refusal::kNone) {
    throw std::runtime_error("in-process rig: " + ius::runtime::describeCommandResult(result));
  }
}

Figures contactAndScan(Phantom phantom, const std::string& board_dir, double depth_m) {
  RigOptions options;
  options.phantom = phantom;
  options.start_height_m = 0.005;  // the F/T is tared only more than 3 mm clear of the surface
  options.board_dir = board_dir;
  ClosedLoopRig rig(options);  // latched `restarted`, then reset and tared, as ius-control
  Figures figures;
  requireApplied(rig.contact(-depth_m));
  runUntilIdle(rig, 0.5, 3.0);
  for (const auto& row : rig.loop().trace()) figures.safety_events += row.status != 0;
  const auto& hold = rig.loop().trace();
  for (std::size_t i = hold.size() - 200; i < hold.size(); ++i) {
    figures.hold_force_n += hold[i].force.dot(rig.truthPoint(hold[i].tcp).normal) / 200.0;
  }
  rig.loop().clearTrace();

  ius::runtime::RasterPattern raster;  // two lines along s1, 4 mm apart
  raster.s1_start_m = rig.start()[0];
  raster.s2_start_m = rig.start()[1];
  raster.length_m = 0.02;
  raster.width_m = 0.004;
  raster.spacing_m = 0.004;
  raster.speed_m_s = 0.01;
  requireApplied(rig.raster(raster));
  runUntilIdle(rig, 0.0, 8.0);
  const auto& trace = rig.loop().trace();
  double sum_d = 0.0, sum_a = 0.0, sum_eq = 0.0;
  const double stiffness_d = rig.board().gains.surface.stiffness[2];
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const auto& row = trace[i];
    const auto truth = rig.truthPoint(row.tcp);
    const double error = truth.signed_distance - row.rho_desired[2];
    sum_d += error * error;
    // In contact the impedance's rest point is not d_d: the tissue's force F_n balances
    // K_d (d_d - d), so d settles at d_eq = d_d + F_n / K_d. Tracking is measured against that.
    const double d_eq = row.rho_desired[2] + row.force.dot(truth.normal) / stiffness_d;
    const double eq_error = truth.signed_distance - d_eq;
    sum_eq += eq_error * eq_error;
    const double angle = std::acos(std::clamp(-row.tcp_axis.dot(truth.normal), -1.0, 1.0));
    sum_a += angle * angle;
    figures.peak_force_n = std::max(figures.peak_force_n, row.force.norm());
    figures.safety_events += row.status != 0;
    if (i > 0) {
      figures.max_torque_step_nm =
          std::max(figures.max_torque_step_nm, (row.tau - trace[i - 1].tau).cwiseAbs().maxCoeff());
      figures.path_mm += 1e3 * (row.tcp - trace[i - 1].tcp).norm();
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(trace.size(), 1));
  figures.d_error_rms_mm = 1e3 * std::sqrt(sum_d / n);
  figures.d_eq_error_rms_mm = 1e3 * std::sqrt(sum_eq / n);
  figures.alignment_rms_deg = std::sqrt(sum_a / n) * 180.0 / M_PI;
  return figures;
}

// Hold from 0.5 s, contact 4 mm into the dome at 3 s, 10 simulated seconds in all. The
// orchestrator sends `reset` first (ius-control starts latched after a restart). Adds the
// failed bounds to `verdict`; returns false if a process failed (non-zero exit); a process that
// cannot start throws.
bool overTheBuses(const std::string& board_dir, const std::string& sim_bin,
                  const std::string& control_bin, const ius::board::Board& board,
                  Verdict& verdict) {
  constexpr double kDurationS = 10.0;
  std::printf("\nover the virtual CAN buses: ius-sim + ius-control as processes\n");
  std::printf("  lockstep on the simulated clock; hold at 0.5 s, contact -4 mm at 3 s, %.0f s\n",
              kDurationS);
  std::printf("  %s\n  %s\n\n", sim_bin.c_str(), control_bin.c_str());
  std::fflush(stdout);
  ius::orchestrator::SimSessionOptions options;
  options.sim_binary = sim_bin;
  options.control_binary = control_bin;
  options.board_dir = board_dir;
  options.duration_s = kDurationS;
  // As root (the RT box, or make demo here) the RT thread runs as the board says: SCHED_FIFO
  // on its CPU with mlockall. Otherwise it runs as an ordinary thread.
  options.control_realtime = ::geteuid() == 0;
  ius::orchestrator::HoldContactPlan plan;
  plan.contact_depth_m = -0.004;
  const auto run = ius::orchestrator::runHoldThenContact(options, plan);
  const auto& sim = run.outcome.sim;
  const auto& control = run.outcome.control;

  // In contact (1 s before the end, from `status`), then the SIGTERM's category-1 stop.
  const double force = run.contact_force_n;
  const double force_after_stop = sim.number("sim_contact_force_n");
  const double overruns = control.number("overruns");
  // The operator's reset and the closing stop are logged; anything else is a fault.
  const double safety = control.number("safety_events");
  const std::string& log = run.outcome.control_stdout;
  const bool reset_logged = log.find("safety_event reset") != std::string::npos;
  const bool stop_logged = log.find("safety_event operator_stop") != std::string::npos;
  const double faults = safety - (reset_logged ? 1 : 0) - (stop_logged ? 1 : 0);
  std::printf("  %-34s %12.2e rad\n", "hold error (max joint, at 2.9 s)", run.hold_error_rad);
  std::printf("  %-34s %12.3f N\n", "contact force (ius-control, at 9 s)", force);
  std::printf("  %-34s %12.3f N\n", "true force after the final stop", force_after_stop);
  std::printf("  %-34s %12d\n", "brakes on after the final stop",
              static_cast<int>(sim.number("sim_brakes")));
  std::printf("  %-34s %12.0f\n", "control overruns", overruns);
  std::printf("  %-34s %12.1f us\n", "step time max", control.number("step_time_max_us"));
  std::printf("  %-34s %12.0f (%s; reset and the closing stop: %d)\n", "safety events", safety,
              control.text("safety_state").c_str(), int(reset_logged) + int(stop_logged));
  std::printf("  %-34s %12.3f s\n", "simulated time", sim.number("sim_time_s"));
  std::printf("  %-34s %12.3f s (%.3f s with start-up)\n", "wall time", sim.number("sim_wall_s"),
              run.outcome.wall_s);
  std::printf("  %-34s %12d / %d\n", "exit codes (ius-sim / ius-control)", run.outcome.sim_exit,
              run.outcome.control_exit);
  const bool replies_ok = run.reset_reply.rfind("ok", 0) == 0 &&
                          run.hold_reply.rfind("ok", 0) == 0 &&
                          run.contact_reply.rfind("ok", 0) == 0;
  const double limit = board.limits.force.contact_limit_n;
  // NaN (a figure missing) fails every bound: each comparison is written to hold only for a
  // real number in range.
  verdict.require(faults == 0, "processes: safety events besides reset and stop", faults, "!=", 0,
                  "");
  verdict.require(stop_logged, "processes: SIGTERM ran the category-1 stop", 0, "!=", 1, "");
  verdict.require(sim.number("sim_brakes") == 1, "processes: brakes on after the stop",
                  sim.number("sim_brakes"), "!=", 1, "");
  verdict.require(force > 0.3, "processes: contact force (ius-control)", force, "<=", 0.3, "N");
  verdict.require(force < limit, "processes: contact force (ius-control)", force, ">=", limit, "N",
                  " (limits.force.contact_limit_n)");

  verdict.require(replies_ok, "processes: commands answered ok", 0, "!=", 1, "");
  // An overrun is a control step longer than the period in wall time. With the RT thread (as
  // root) it is the controller's figure and a bound; without it (an ordinary thread on a
  // shared machine) it measures the machine's other load and is printed only.
  if (options.control_realtime) {
    verdict.require(overruns == 0, "processes: control overruns", overruns, "!=", 0, "");
  } else if (overruns != 0) {
    std::printf(
        "  (overruns: ius-control runs without its RT thread here, so other load on the\n"
        "   machine shows up in it; it is a bound only with the RT thread, as root)\n");
  }
  if (!replies_ok) {
    std::printf("  commands: reset -> '%s', hold -> '%s', contact -> '%s'\n",
                run.reset_reply.c_str(), run.hold_reply.c_str(), run.contact_reply.c_str());
  }
  const bool exited_ok = run.outcome.sim_exit == 0 && run.outcome.control_exit == 0;
  verdict.require(exited_ok, "processes: exit codes ius-sim / ius-control",
                  run.outcome.sim_exit != 0 ? run.outcome.sim_exit : run.outcome.control_exit,
                  "!=", 0, "");
  if (!exited_ok) {
    std::fprintf(stderr,
                 "ius-demo: a process failed; ius-sim stderr:\n%s\nius-control stderr:\n%s\n",
                 run.outcome.sim_stderr.c_str(), run.outcome.control_stderr.c_str());
  }
  return exited_ok;
}

}  // namespace

int main(int argc, char** argv) {
  std::string board_dir = ius::paths::defaultBoardDir().string();
  std::string bin_dir;
  double depth_mm = 2.0;
  CLI::App app{
      "ius-demo: the closed loop on the simulated board (plane and dome), then ius-sim and "
      "ius-control as processes; exits non-zero when a bound of its verdict fails"};
  app.add_option("--board", board_dir, "board directory ($IUS_BOARD overrides the default)")
      ->capture_default_str();
  app.add_option("--bin-dir", bin_dir,
                 "where ius-sim and ius-control are (default: this build's, or beside ius-demo)");
  app.add_option("--depth-mm", depth_mm, "contact depth d_d below the surface, in-process rig")
      ->check(CLI::Range(0.1, 10.0))
      ->capture_default_str();
  if (const auto exit = ius::cli::parse(app, argc, argv)) return *exit;
  std::string sim_bin = ius::paths::siblingProgram("ius-sim", IUS_DEMO_SIM_BIN).string();
  std::string control_bin =
      ius::paths::siblingProgram("ius-control", IUS_DEMO_CONTROL_BIN).string();
  if (!bin_dir.empty()) {
    sim_bin = bin_dir + "/ius-sim";
    control_bin = bin_dir + "/ius-control";
  }
  try {
    const ius::board::Board board = ius::board::loadBoard(board_dir);
    std::printf("ius-demo: board '%s', MuJoCo plant + Winkler tissue, 1 kHz lockstep\n",
                board.name.c_str());
    std::printf("  contact at d_d = -%.1f mm, hold 0.5 s, raster 2 x 20 mm at 10 mm/s\n\n",
                depth_mm);
    std::printf("%-8s %10s %12s %13s %14s %14s %10s %9s %8s\n", "phantom", "hold [N]",
                "|d-d_d| [mm]", "|d-d_eq| [mm]", "align RMS [deg]", "max dtau [Nm]", "peak [N]",
                "path [mm]", "safety");
    // The control-core issue's bounds: |d - d_eq| RMS <= 0.5 mm (about the impedance's rest
    // point in contact; |d - d_d| is printed, it includes the deflection F_n / K_d), alignment <= 2
    // deg RMS, no safety intervention, and on the dome no one-cycle torque step above twice the
    // plane's; and the probe in contact: hold force >= kMinHoldForceN, peak below the board's
    // limit.
    Verdict rig_verdict;
    const double limit = board.limits.force.contact_limit_n;
    double plane_torque_step = 0.0;
    for (Phantom phantom : {Phantom::kPlane, Phantom::kDome}) {
      const Figures f = contactAndScan(phantom, board_dir, depth_mm * 1e-3);
      const std::string name = ius::procedure::toString(phantom);
      std::printf("%-8s %10.3f %12.3f %13.3f %14.3f %14.3f %10.3f %9.1f %8d\n", name.c_str(),
                  f.hold_force_n, f.d_error_rms_mm, f.d_eq_error_rms_mm, f.alignment_rms_deg,
                  f.max_torque_step_nm, f.peak_force_n, f.path_mm, f.safety_events);
      rig_verdict.require(f.safety_events == 0, name + ": safety cycles", f.safety_events, "!=", 0,
                          "");
      rig_verdict.require(f.d_eq_error_rms_mm <= 0.5, name + ": |d - d_eq| RMS",
                          f.d_eq_error_rms_mm, ">", 0.5, "mm", " (d_eq = d_d + F_n / K_d)");
      rig_verdict.require(f.alignment_rms_deg <= 2.0, name + ": alignment RMS", f.alignment_rms_deg,
                          ">", 2.0, "deg");
      rig_verdict.require(f.hold_force_n >= kMinHoldForceN, name + ": hold force (not in contact)",
                          f.hold_force_n, "<", kMinHoldForceN, "N");
      rig_verdict.require(f.peak_force_n < limit, name + ": peak force", f.peak_force_n,
                          ">=", limit, "N", " (limits.force.contact_limit_n)");
      if (phantom == Phantom::kPlane) plane_torque_step = f.max_torque_step_nm;
      if (phantom == Phantom::kDome) {
        rig_verdict.require(f.max_torque_step_nm <= 2.0 * plane_torque_step,
                            name + ": max one-cycle torque step", f.max_torque_step_nm, ">",
                            2.0 * plane_torque_step, "Nm", " (twice the plane's)");
      }
    }
    std::printf("\n'safety' counts cycles in which the monitor overrode the controller.\n");
    rig_verdict.print("plane and dome scans");
    Verdict process_verdict;
    const bool processes_ran =
        overTheBuses(board_dir, sim_bin, control_bin, board, process_verdict);
    std::printf("\n");
    process_verdict.print("multi-process run");
    const bool all_ok = rig_verdict.ok() && process_verdict.ok() && processes_ran;
    std::printf("\nius-demo: %s\n", all_ok ? "every bound holds" : "a bound FAILED (exit 1)");
    return all_ok ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ius-demo: %s\n", error.what());
    return 1;
  }
}
