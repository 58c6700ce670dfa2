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
  // The operator's reset at the start and the category-1 stop of the SIGTERM at the end are the
  // only safety events; nothing tripped in between.
  CHECK(control.number("safety_events") == 2);
  CHECK(run.outcome.control_stdout.find("safety_event reset") != std::string::npos);
  CHECK(run.outcome.control_stdout.find("safety_event operator_stop") != std::string::npos);
  CHECK(control.number("master_events") == 0);
  CHECK(control.text("safety_state") == "stop1");
  CHECK(run.outcome.control_stderr.find("category-1 stop done, torque off") != std::string::npos);
  CHECK(sim.number("sim_brakes") == 1);  // the stop ended with the brakes holding the arm
  CHECK(run.reset_reply.rfind("ok reset", 0) == 0);
  CHECK(run.status_at_force_sample.find("state=normal") != std::string::npos);
  CHECK(run.status_at_force_sample.find("drives=enabled") != std::string::npos);
  CHECK(run.hold_error_rad < 0.005);
  // Step overruns are wall-clock figures (reported, asserted by the bench, not here).
  std::printf(
      "multi-process: hold error %.2e rad, contact force %.3f N, overruns %s, step max %s, "
      "wall %s\n",
      run.hold_error_rad, run.contact_force_n, control.text("overruns").c_str(),
      control.text("step_time_max_us").c_str(), sim.text("sim_wall_s").c_str());
}

}  // namespace

TEST_CASE("multi-process: ius-sim and ius-control hold the arm in lockstep over the buses",
          "[multiprocess]") {
  const HoldContactRun run = runProcesses(4.0, false);
  checkRun(run, 4.0);
  CHECK(run.contact_force_n < 0.3);
}

TEST_CASE("multi-process: hold, then contact on the dome for 10 simulated seconds",
          "[multiprocess]") {
  const HoldContactRun run = runProcesses(10.0, true);
  checkRun(run, 10.0);
  CHECK(run.contact_force_n > 0.3);
}
