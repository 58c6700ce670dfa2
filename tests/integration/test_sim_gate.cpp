// Issue 13 item 5: deterministic commands in simulated time. ius-sim --gate holds its clock at
// the orchestrator's gate (orchestrator/sim_gate.hpp); commands sent through the gate take
// effect at a known cycle, so two runs of the same script write byte-identical telemetry.
//   - the gate stops the clock: ius-sim alone, with this test playing the controller's side of
//     the lockstep, never passes the gate and stops exactly on it (boundaries) or at the next
//     boundary; a clock without a gate is an error naming the clock;
//   - two gated sessions of ius-sim + ius-control (the built binaries) run reset, hold,
//     move_joints and contact on the dome: their telemetry.csv and safety_events.csv are
//     byte-identical, and the telemetry shows what the script did.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/shared_clock.hpp"
#include "orchestrator/orchestrator_error.hpp"
#include "orchestrator/process.hpp"
#include "orchestrator/scratch_space.hpp"
#include "orchestrator/sim_gate.hpp"
#include "orchestrator/sim_session.hpp"

using namespace ius;
using orchestrator::SimGate;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

// Where two texts first differ, as "line N: 'a' vs 'b'" ("" if equal).
std::string firstDifference(const std::string& a, const std::string& b) {
  const auto la = lines(a), lb = lines(b);
  for (std::size_t i = 0; i < std::max(la.size(), lb.size()); ++i) {
    const std::string x = i < la.size() ? la[i] : "(end)";
    const std::string y = i < lb.size() ? lb[i] : "(end)";
    if (x != y) return "line " + std::to_string(i + 1) + ": '" + x + "' vs '" + y + "'";
  }
  return "";
}

void waitForLine(const std::string& path, const std::string& line, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (auto seen = lines(slurp(path)); std::find(seen.begin(), seen.end(), line) == seen.end();
       seen = lines(slurp(path))) {
    REQUIRE(std::chrono::steady_clock::now() < deadline);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

struct GatedRun {
  std::string telemetry, events;
  std::vector<std::string> replies;
  orchestrator::SessionOutcome outcome;
};

// The script, all through the gate: reset at 0.5 s, hold, a joint move, contact on the dome.
GatedRun runScript(const std::string& telemetry_dir) {
  orchestrator::SimSessionOptions options;
  options.sim_binary = IUS_SIM_BIN;
  options.control_binary = IUS_CONTROL_BIN;
  options.board_dir = std::string(IUS_BOARDS_DIR) + "/sim";
  options.duration_s = 5.6;
  options.gated = true;
  options.control_period_s = 0.001;  // boards/sim: 1 kHz
  options.control_args = {"--telemetry", telemetry_dir};
  GatedRun run;
  {
    orchestrator::SimSession session(options);
    SimGate& gate = *session.gate();
    CHECK(gate.simTime() == 0.0);
    const auto send = [&](const std::string& line) {
      run.replies.push_back(gate.command(session.socketPath(), line, options.control_period_s));
      return run.replies.back();
    };
    gate.runTo(0.5);
    send("reset");
    send("hold");
    gate.runTo(1.0);
    // Joint 7 (about the probe axis) 0.05 rad on, from the held posture as published while
    // paused (the same bits in every run).
    const auto state = session.robotState();
    REQUIRE(state);
    char line[512];
    std::snprintf(line, sizeof(line), "move_joints %.17g %.17g %.17g %.17g %.17g %.17g %.17g 0.5",
                  state->q[0], state->q[1], state->q[2], state->q[3], state->q[4], state->q[5],
                  state->q[6] + 0.05);
    send(line);
    gate.runTo(2.0);
    send("contact -0.004");
    gate.runTo(2.5);
    // The gate closed for longer than limits.input_age.command_s (0.5 s) of wall time, in
    // contact: the command-age watch ages on the loop's (simulated) clock, so nothing fires.
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    gate.runTo(4.5);
    run.replies.push_back(gate.command(session.socketPath(), "status", 0.001));
    run.outcome = session.finish();
  }
  run.telemetry = slurp(telemetry_dir + "/telemetry.csv");
  run.events = slurp(telemetry_dir + "/safety_events.csv");
  return run;
}

}  // namespace

TEST_CASE("sim gate: the simulated clock never passes the gate", "[multiprocess][sim_gate]") {
  orchestrator::ScratchSpace scratch("ius-gate");
  const std::string clock_name = scratch.token();
  orchestrator::ChildProcess sim = orchestrator::ChildProcess::spawn(
      {IUS_SIM_BIN, "--board", std::string(IUS_BOARDS_DIR) + "/sim", "--clock", clock_name,
       "--bus-prefix", clock_name + "_", "--mesh-shm", "/" + clock_name + "-mesh", "--no-mesh",
       "--duration", "30", "--gate"},
      scratch.path("sim.out"), scratch.path("sim.err"));
  waitForLine(scratch.path("sim.out"), "ready", 60.0);

  // The controller's side of the lockstep: each boundary's cycle "runs" at once.
  const std::int64_t period_ns = 1'000'000;
  can::SharedClock clock(clock_name);
  can::SharedClock done(clock_name + "_done");
  can::SharedClock gate_clock(clock_name + "_gate");
  std::atomic<bool> stop{false};
  std::atomic<std::int64_t> worst_overshoot_ns{INT64_MIN};
  std::thread controller([&] {
    while (!stop.load()) {
      const std::int64_t now = clock.nowNs();
      // Clock first, gate after: the gate only grows, so now > gate is a real overshoot.
      const std::int64_t gate_now = gate_clock.nowNs();
      worst_overshoot_ns.store(std::max(worst_overshoot_ns.load(), now - gate_now));
      const std::int64_t boundary = now - (now - can::kNsPerS) % period_ns;
      if (done.nowNs() < boundary) done.set(boundary);
      std::this_thread::sleep_for(std::chrono::microseconds(5));
    }
  });

  SimGate gate(clock_name, 20.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  CHECK(gate.simTime() == 0.0);  // paused at the start
  CHECK(gate.gateTime() == 0.0);
  gate.runTo(0.25);
  CHECK(gate.simTime() == 0.25);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // it stays there
  CHECK(gate.simTime() == 0.25);
  gate.runFor(0.5);
  CHECK(gate.simTime() == Approx(0.75).margin(1e-12));
  gate.runTo(0.5);  // the past: nothing moves back or on
  CHECK(gate.simTime() == Approx(0.75).margin(1e-12));
  CHECK(gate.gateTime() == Approx(0.75).margin(1e-12));
  for (int i = 0; i < 50; ++i) gate.runFor(0.001);
  CHECK(gate.simTime() == Approx(0.8).margin(1e-12));
  const std::int64_t overshoot_on_boundaries = worst_overshoot_ns.load();
  // Between two boundaries the clock runs to the next one (and no further).
  gate.runTo(0.8005);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  CHECK(gate.simTime() == Approx(0.801).margin(1e-12));
  stop.store(true);
  controller.join();
  CHECK(overshoot_on_boundaries <= 0);
  CHECK(worst_overshoot_ns.load() <= period_ns);
  sim.stop(10.0);

  // A clock without a gate: the error names the clock.
  try {
    SimGate missing(clock_name + "_nothing", 0.1);
    FAIL("no error for a missing clock");
  } catch (const orchestrator::OrchestratorError& error) {
    CHECK(std::string(error.what()).find(clock_name + "_nothing") != std::string::npos);
  }
}

TEST_CASE("sim gate: two gated runs of the same script write byte-identical telemetry",
          "[multiprocess][sim_gate]") {
  orchestrator::ScratchSpace scratch("ius-gate-runs");
  const GatedRun first = runScript(scratch.path("run1"));
  const GatedRun second = runScript(scratch.path("run2"));
  UNSCOPED_INFO("control.err: " << first.outcome.control_stderr);
  UNSCOPED_INFO("control.out: " << first.outcome.control_stdout);

  // The script did what it says, in both runs.
  REQUIRE(first.replies.size() == 5);
  CHECK(first.replies[0].rfind("ok reset", 0) == 0);
  CHECK(first.replies[1].rfind("ok hold", 0) == 0);
  CHECK(first.replies[2].rfind("ok move_joints", 0) == 0);
  CHECK(first.replies[3].rfind("ok contact", 0) == 0);
  CHECK(first.replies[4].find("mode=contact") != std::string::npos);
  CHECK(first.replies[4].find("state=normal") != std::string::npos);
  CHECK(first.replies == second.replies);
  CHECK(first.outcome.control_exit == 0);
  CHECK(first.outcome.sim_exit == 0);
  CHECK(first.outcome.control_stderr.find("NMT pre-operational reported by every node") !=
        std::string::npos);
  CHECK(first.outcome.control.number("telemetry_rows_dropped") == 0);
  CHECK(first.outcome.control.number("telemetry_events_dropped") == 0);

  // Byte-identical.
  INFO("first difference: " << firstDifference(first.telemetry, second.telemetry));
  CHECK(first.telemetry.size() == second.telemetry.size());
  CHECK(first.telemetry == second.telemetry);
  INFO("events: " << first.events << " vs " << second.events);
  CHECK(first.events == second.events);

  // What the telemetry shows: the header of the run folder, one row per cycle up to the stop,
  // contact force on the dome with rho and rho_d, the reset and the operator's stop as events.
  const auto rows = lines(first.telemetry);
  REQUIRE(rows.size() > 4000);
  CHECK(rows[0] ==
        "t_s,cycle,mode,state,safety,in_contact,force_n,q1,q2,q3,q4,q5,q6,q7,tau1,tau2,tau3,tau4,"
        "tau5,tau6,tau7,fx,fy,fz,tx,ty,tz,s1,s2,d,align_deg,s1_d,s2_d,d_d,psi_d,tcp_x,tcp_y,"
        "tcp_z,tcp_qw,tcp_qx,tcp_qy,tcp_qz");
  const std::size_t columns = splitCsv(rows[0]).size();
  bool saw_contact = false, saw_move = false;
  double previous_t = -1.0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto cells = splitCsv(rows[i]);
    REQUIRE(cells.size() == columns);
    const double t = std::stod(cells[0]);
    REQUIRE(t == Approx(previous_t < 0 ? t : previous_t + 0.001).margin(1e-9));  // every cycle
    previous_t = t;
    if (cells[2] == "move_joints") saw_move = true;
    if (t > 4.3 && t < 4.5) {
      CHECK(cells[2] == "contact");
      CHECK(cells[5] == "1");
      CHECK(std::stod(cells[6]) > 0.3);
      CHECK(std::stod(cells[33]) == Approx(-0.004).margin(1e-6));  // d_d
      CHECK(std::abs(std::stod(cells[29]) - std::stod(cells[33])) < 0.004);
      saw_contact = true;
    }
  }
  CHECK(saw_move);
  CHECK(saw_contact);
  // The last row: the stop (sent at 5 s) has run its stop1_duration_s (0.3 s) to torque off.
  CHECK(previous_t == Approx(5.3).margin(0.05));
  CHECK(first.events.find(",reset,") != std::string::npos);
  CHECK(first.events.find(",operator_stop,") != std::string::npos);
  CHECK(first.events.find(",command_age,") == std::string::npos);
  CHECK(lines(first.events).size() == 3);  // the header, the reset, the stop: nothing else
  std::printf("sim gate: %zu telemetry rows, %zu bytes, identical: %s\n", rows.size() - 1,
              first.telemetry.size(), first.telemetry == second.telemetry ? "yes" : "no");
}
