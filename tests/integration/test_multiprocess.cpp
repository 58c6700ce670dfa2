// Issue 4 item 9: ius-sim and ius-control as real processes (the built binaries), lockstep on
// the simulator's shared clock over the virtual CAN buses. The arm is held, then contact is
// made on the dome through the command socket, for 10 simulated seconds. The processes are run
// by the orchestrator's session (src/orchestrator), as ius-demo runs them.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "orchestrator/hold_contact_run.hpp"

namespace {

using ius::orchestrator::HoldContactPlan;
using ius::orchestrator::HoldContactRun;

// Runs both processes for `duration` simulated seconds: hold from 0.5 s; with `contact`, the
// contact command (4 mm into the tissue) at 3 s. The hold error is read from the robot-state
// channel at 2.9 s against the simulator's start posture.
HoldContactRun runProcesses(double duration, bool contact) {
  ius::orchestrator::SimSessionOptions options;
  options.sim_binary = IUS_SIM_BIN;
  options.control_binary = IUS_CONTROL_BIN;
  options.board_dir = std::string(IUS_BOARDS_DIR) + "/sim";
  options.duration_s = duration;
  HoldContactPlan plan;
  if (contact) plan.contact_depth_m = -0.004;
  HoldContactRun run = ius::orchestrator::runHoldThenContact(options, plan);
  CHECK(run.hold_reply.rfind("ok", 0) == 0);
  if (contact) CHECK(run.contact_reply.rfind("ok", 0) == 0);
  UNSCOPED_INFO("sim.err: " << run.outcome.sim_stderr);
  UNSCOPED_INFO("control.err: " << run.outcome.control_stderr);
  UNSCOPED_INFO("control.out: " << run.outcome.control_stdout);
  return run;
}

void checkRun(const HoldContactRun& run, double duration) {
  const auto& sim = run.outcome.sim;
  const auto& control = run.outcome.control;
  CHECK(run.outcome.sim_exit == 0);
  CHECK(run.outcome.control_exit == 0);
  REQUIRE(sim.has("sim_time_s"));
  CHECK(sim.number("sim_time_s") == Approx(duration));
  REQUIRE(control.has("safety_events"));
  CHECK(control.number("safety_events") == 0);
  CHECK(control.number("master_events") == 0);
  CHECK(control.text("safety_state") == "normal");
  CHECK(run.hold_error_rad < 0.005);
  // Step overruns are wall-clock figures (reported, asserted by the bench, not here).
  std::printf(
      "multi-process: hold error %.2e rad, contact force %s, overruns %s, step max %s, "
      "wall %s\n",
      run.hold_error_rad, control.text("contact_force_n").c_str(), control.text("overruns").c_str(),
      control.text("step_time_max_us").c_str(), sim.text("sim_wall_s").c_str());
}

}  // namespace

TEST_CASE("multi-process: ius-sim and ius-control hold the arm in lockstep over the buses",
          "[multiprocess]") {
  const HoldContactRun run = runProcesses(4.0, false);
  checkRun(run, 4.0);
  CHECK(run.outcome.control.number("contact_force_n") < 0.3);
}

TEST_CASE("multi-process: hold, then contact on the dome for 10 simulated seconds",
          "[multiprocess]") {
  const HoldContactRun run = runProcesses(10.0, true);
  checkRun(run, 10.0);
  CHECK(run.outcome.control.number("contact_force_n") > 0.3);
}
