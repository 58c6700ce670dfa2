// ius-demo: the most complete closed loop the project has, on the simulated board.
// The real RT parts (surface query, setpoints, surface impedance controller, safety monitor)
// close the loop over the MuJoCo plant with Winkler tissue, in lockstep at the board's rate:
// contact by ramping d_d, hold, then a short raster at 10 mm/s, on the plane and on the
// brain-like dome. It prints the figures the control-core issue asks for.
// Then the same system as deployed: ius-sim and ius-control as separate processes over the
// virtual CAN buses, lockstep on the simulated clock; hold, then contact on the dome.
//   ius-demo [--board DIR] [--bin-dir DIR]   (--bin-dir: where ius-sim and ius-control are;
//                                             default: where this build put them)
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "orchestrator/hold_contact_run.hpp"
#include "sim/procedure/closed_loop_rig.hpp"

namespace {

using ius::procedure::ClosedLoopRig;
using ius::procedure::Phantom;
using ius::procedure::RigOptions;

struct Figures {
  double hold_force_n = 0.0;
  double d_error_rms_mm = 0.0;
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

Figures contactAndScan(Phantom phantom, const std::string& board_dir) {
  RigOptions options;
  options.phantom = phantom;
  options.start_height_m = 0.003;
  options.board_dir = board_dir;
  ClosedLoopRig rig(options);
  Figures figures;
  rig.setpoints().pushDepth(-0.001);
  runUntilIdle(rig, 0.5, 3.0);
  for (const auto& row : rig.loop().trace()) figures.safety_events += row.status != 0;
  const auto& hold = rig.loop().trace();
  for (std::size_t i = hold.size() - 200; i < hold.size(); ++i) {
    figures.hold_force_n += hold[i].force.dot(rig.truthPoint(hold[i].tcp).normal) / 200.0;
  }
  rig.loop().clearTrace();

  ius::controller::RasterSpec raster;
  raster.start = rig.start().head<2>();
  raster.line_length_m = 0.02;
  raster.line_spacing_m = 0.004;
  raster.line_count = 2;
  raster.speed_m_s = 0.01;
  rig.setpoints().pushRaster(raster);
  runUntilIdle(rig, 0.0, 8.0);
  const auto& trace = rig.loop().trace();
  double sum_d = 0.0, sum_a = 0.0;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const auto& row = trace[i];
    const auto truth = rig.truthPoint(row.tcp);
    const double error = truth.signed_distance - row.rho_desired[2];
    sum_d += error * error;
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
  figures.alignment_rms_deg = std::sqrt(sum_a / n) * 180.0 / M_PI;
  return figures;
}

// Hold from 0.5 s, contact 4 mm into the dome at 3 s, 10 simulated seconds in all. Returns
// false if a process failed (non-zero exit); a process that cannot start throws.
bool overTheBuses(const std::string& board_dir, const std::string& sim_bin,
                  const std::string& control_bin) {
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

  const double force = control.number("contact_force_n");
  const double overruns = control.number("overruns");
  const double safety = control.number("safety_events");
  std::printf("  %-34s %12.2e rad\n", "hold error (max joint, at 2.9 s)", run.hold_error_rad);
  std::printf("  %-34s %12.3f N\n", "contact force (ius-control)", force);
  std::printf("  %-34s %12.3f N\n", "contact force (simulator, true)",
              sim.number("sim_contact_force_n"));
  std::printf("  %-34s %12.0f\n", "control overruns", overruns);
  std::printf("  %-34s %12.1f us\n", "step time max", control.number("step_time_max_us"));
  std::printf("  %-34s %12.0f (%s)\n", "safety events", safety,
              control.text("safety_state").c_str());
  std::printf("  %-34s %12.3f s\n", "simulated time", sim.number("sim_time_s"));
  std::printf("  %-34s %12.3f s (%.3f s with start-up)\n", "wall time", sim.number("sim_wall_s"),
              run.outcome.wall_s);
  std::printf("  %-34s %12d / %d\n", "exit codes (ius-sim / ius-control)", run.outcome.sim_exit,
              run.outcome.control_exit);
  const bool replies_ok =
      run.hold_reply.rfind("ok", 0) == 0 && run.contact_reply.rfind("ok", 0) == 0;
  const bool in_bounds = overruns == 0 && safety == 0 && force > 0.3 && replies_ok;
  std::printf("\nmulti-process run %s (0 overruns, 0 safety events, force > 0.3 N)\n",
              in_bounds ? "within the bounds" : "OUT of bounds");
  if (overruns > 0) {
    std::printf(
        "  (an overrun is a control step longer than the period in wall time; ius-control\n"
        "   runs with --no-rt here, so other load on the machine shows up in it)\n");
  }
  if (!replies_ok) {
    std::printf("  commands: hold -> '%s', contact -> '%s'\n", run.hold_reply.c_str(),
                run.contact_reply.c_str());
  }
  const bool exited_ok = run.outcome.sim_exit == 0 && run.outcome.control_exit == 0;
  if (!exited_ok) {
    std::fprintf(stderr,
                 "ius-demo: a process failed; ius-sim stderr:\n%s\nius-control stderr:\n%s\n",
                 run.outcome.sim_stderr.c_str(), run.outcome.control_stderr.c_str());
  }
  return exited_ok;
}

// The build tree's binary, or (installed demo) the one beside this executable.
std::string beside(const std::string& built, const char* name) {
  std::error_code error;
  if (std::filesystem::exists(built, error)) return built;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? built : (self.parent_path() / name).string();
}

}  // namespace

int main(int argc, char** argv) {
  std::string board_dir = "boards/sim";
  std::string sim_bin = beside(IUS_DEMO_SIM_BIN, "ius-sim");
  std::string control_bin = beside(IUS_DEMO_CONTROL_BIN, "ius-control");
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--board") == 0 && has_value) {
      board_dir = argv[++i];
    } else if (std::strcmp(argv[i], "--bin-dir") == 0 && has_value) {
      const std::string dir = argv[++i];
      sim_bin = dir + "/ius-sim";
      control_bin = dir + "/ius-control";
    } else {
      std::fprintf(stderr, "usage: %s [--board DIR] [--bin-dir DIR]\n", argv[0]);
      return 2;
    }
  }
  try {
    std::printf("ius-demo: board 'sim', MuJoCo plant + Winkler tissue, 1 kHz lockstep\n");
    std::printf("  contact at d_d = -1 mm, hold 0.5 s, raster 2 x 20 mm at 10 mm/s\n\n");
    std::printf("%-8s %10s %12s %14s %14s %10s %9s %8s\n", "phantom", "hold [N]", "|d-d_d| [mm]",
                "align RMS [deg]", "max dtau [Nm]", "peak [N]", "path [mm]", "safety");
    // The control-core issue's bounds: |d - d_d| RMS <= 0.5 mm, alignment <= 2 deg RMS, no
    // safety intervention, and on the dome no one-cycle torque step above twice the plane's.
    bool within = true;
    double plane_torque_step = 0.0;
    for (Phantom phantom : {Phantom::kPlane, Phantom::kDome}) {
      const Figures f = contactAndScan(phantom, board_dir);
      std::printf("%-8s %10.3f %12.3f %14.3f %14.3f %10.3f %9.1f %8d\n",
                  ius::procedure::toString(phantom), f.hold_force_n, f.d_error_rms_mm,
                  f.alignment_rms_deg, f.max_torque_step_nm, f.peak_force_n, f.path_mm,
                  f.safety_events);
      within =
          within && f.safety_events == 0 && f.d_error_rms_mm <= 0.5 && f.alignment_rms_deg <= 2.0;
      if (phantom == Phantom::kPlane) plane_torque_step = f.max_torque_step_nm;
      if (phantom == Phantom::kDome)
        within = within && f.max_torque_step_nm <= 2.0 * plane_torque_step;
    }
    std::printf("\n'safety' counts cycles in which the monitor overrode the controller.\n");
    std::printf("plane and dome scans %s\n",
                within ? "within the issue's bounds" : "OUT of bounds");
    return overTheBuses(board_dir, sim_bin, control_bin) ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ius-demo: %s\n", error.what());
    return 1;
  }
}
