// Issue 10 (operator-facing safety), the findings that were process-level: ius-sim and
// ius-control as processes over the virtual buses, driven through the command socket and with
// signals, as an operator or a supervisor would. Each case failed before the fix:
//   item 1  stop in contact held 0.5 N with torque on, nothing latched, contact accepted after;
//   item 2  reset answered ok with the drives never re-enabled;
//   item 3  commands answered ok that were never applied (stopped, bad posture);
//   item 4  SIGTERM exited in 0.17 s with the probe in tissue, brakes released;
//   item 5  a 1 ms move to a far posture was accepted;
//   item 7  the command-age watch could never fire;
//   item 8  the state channel's tcp_position stayed (0, 0, 0);
//   item 13 a (re)started controller reported normal and could move without a reset.
#include <catch2/catch.hpp>

#include <signal.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "orchestrator/sim_session.hpp"

namespace {

using ius::orchestrator::SimSession;
using ius::orchestrator::SimSessionOptions;

SimSessionOptions sessionOptions(double duration_s) {
  SimSessionOptions options;
  options.sim_binary = IUS_SIM_BIN;
  options.control_binary = IUS_CONTROL_BIN;
  options.board_dir = std::string(IUS_BOARDS_DIR) + "/sim";
  options.duration_s = duration_s;
  return options;
}

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The number after "<key>=" in a status line (NaN if absent).
double statusNumber(const std::string& status, const std::string& key) {
  const std::size_t at = status.find(" " + key + "=");
  if (at == std::string::npos) return std::nan("");
  return std::atof(status.c_str() + at + key.size() + 2);
}

// reset, hold, then contact 4 mm into the dome; returns once in contact (about 2.5 s later).
void resetHoldContact(SimSession& session, double start_s) {
  session.waitUntilSimTime(start_s);
  REQUIRE(startsWith(session.sendCommand("reset"), "ok reset"));
  REQUIRE(startsWith(session.sendCommand("hold"), "ok hold"));
  session.waitUntilSimTime(start_s + 0.5);
  const std::string contact = session.sendCommand("contact -0.004");
  INFO(contact);
  REQUIRE(startsWith(contact, "ok contact"));
  session.waitUntilSimTime(start_s + 3.0);
}

}  // namespace

TEST_CASE("process: a started controller is latched restarted and moves nothing until reset",
          "[multiprocess][operator_safety]") {
  SimSession session(sessionOptions(3.0));
  session.waitUntilSimTime(0.3);
  const std::string status = session.sendCommand("status");
  INFO(status);
  CHECK(contains(status, "state=restarted"));
  CHECK(contains(status, "drives=disabled"));
  CHECK(contains(status, "torque=off"));
  const auto before = session.robotState();
  REQUIRE(before);
  for (const char* line : {"hold", "gravity", "contact -0.004", "approach 0 0 0.01",
                           "move_joints 0 -0.785 0 -2.356 0 1.571 0.785 5"}) {
    const std::string reply = session.sendCommand(line);
    INFO(line << " -> " << reply);
    CHECK(startsWith(reply, "error "));
    CHECK(contains(reply, "state = restarted"));
  }
  session.waitUntilSimTime(1.3);
  const auto after = session.robotState();
  REQUIRE(after);
  for (int i = 0; i < 7; ++i) {
    CHECK(std::abs(after->q[i] - before->q[i]) < 1e-4);  // the brakes hold it
    CHECK(after->tau_command[i] == 0.0);
  }
  // The reset answers once the drives report Operation Enabled (CiA 402), not before.
  CHECK(startsWith(session.sendCommand("reset"), "ok reset"));
  const std::string enabled = session.sendCommand("status");
  INFO(enabled);
  CHECK(contains(enabled, "state=normal"));
  CHECK(contains(enabled, "drives=enabled"));
  CHECK(contains(enabled, "torque=on"));
  CHECK(startsWith(session.sendCommand("hold"), "ok hold"));
  // Item 8: the robot-state channel carries the probe's position (above the dome, not 0).
  const auto held = session.robotState();
  REQUIRE(held);
  const double tcp_norm = std::sqrt(held->tcp_position[0] * held->tcp_position[0] +
                                    held->tcp_position[1] * held->tcp_position[1] +
                                    held->tcp_position[2] * held->tcp_position[2]);
  CHECK(tcp_norm > 0.2);
  CHECK(held->tcp_position[2] > 0.0);
  session.finish();
}

TEST_CASE("process: stop in contact is a latched category-1 stop, and reset brings torque back",
          "[multiprocess][operator_safety]") {
  SimSession session(sessionOptions(7.0));
  resetHoldContact(session, 0.5);
  const std::string in_contact = session.sendCommand("status");
  INFO(in_contact);
  const double force_before = statusNumber(in_contact, "force");
  CHECK(force_before > 0.3);

  CHECK(startsWith(session.sendCommand("stop"), "ok stop"));
  session.waitUntilSimTime(4.5);  // past the 0.3 s braking phase
  const std::string stopped = session.sendCommand("status");
  INFO(stopped);
  CHECK(contains(stopped, "safety=stop1"));
  CHECK(contains(stopped, "torque=off"));
  CHECK(contains(stopped, "drives=disabled"));
  const auto state = session.robotState();
  REQUIRE(state);
  for (int i = 0; i < 7; ++i) CHECK(state->tau_command[i] == 0.0);
  // Latched: nothing moves the arm until reset, and each refusal says why.
  for (const char* line : {"contact -0.004", "hold", "gravity"}) {
    const std::string reply = session.sendCommand(line);
    INFO(line << " -> " << reply);
    CHECK(startsWith(reply, "error "));
    CHECK(contains(reply, "safety stop is latched"));
  }
  // Reset re-enables the drives through CiA 402 and the arm is held again.
  CHECK(startsWith(session.sendCommand("reset"), "ok reset"));
  const std::string again = session.sendCommand("status");
  INFO(again);
  CHECK(contains(again, "state=normal"));
  CHECK(contains(again, "drives=enabled"));
  CHECK(contains(again, "torque=on"));
  CHECK(startsWith(session.sendCommand("hold"), "ok hold"));
  session.waitUntilSimTime(5.5);
  const std::string holding = session.sendCommand("status");
  INFO(holding);
  CHECK(contains(holding, "safety=normal"));
  const auto held = session.robotState();
  REQUIRE(held);
  double tau_norm = 0.0;
  for (int i = 0; i < 7; ++i) tau_norm += held->tau_command[i] * held->tau_command[i];
  CHECK(std::sqrt(tau_norm) > 1.0);  // torque applied again (gravity at least)
  const auto outcome = session.finish();
  CHECK(contains(outcome.control_stdout, "safety_event operator_stop"));
}

TEST_CASE("process: SIGTERM in contact runs the category-1 stop before ius-control exits",
          "[multiprocess][operator_safety]") {
  for (const int signal_number : {SIGTERM, SIGINT}) {
    INFO("signal " << signal_number);
    SimSession session(sessionOptions(6.0));
    resetHoldContact(session, 0.5);
    REQUIRE(::kill(session.control().pid(), signal_number) == 0);
    const auto exit_code = session.control().wait(60.0);
    REQUIRE(exit_code);
    CHECK(*exit_code == 0);
    const auto outcome = session.finish();
    INFO(outcome.control_stderr);
    CHECK(contains(outcome.control_stderr, "category-1 stop done, torque off"));
    CHECK(contains(outcome.control_stdout, "safety_event operator_stop"));
    CHECK(contains(outcome.control_stdout, "safety_state stop1"));
    // The plant: brakes on at the end, never pressed on with the brakes released.
    CHECK(outcome.sim.number("sim_brakes") == 1);
  }
}

TEST_CASE("process: every commanded move is checked against the limits before it starts",
          "[multiprocess][operator_safety]") {
  SimSession session(sessionOptions(4.0));
  session.waitUntilSimTime(0.3);
  REQUIRE(startsWith(session.sendCommand("reset"), "ok reset"));
  REQUIRE(startsWith(session.sendCommand("hold"), "ok hold"));
  const std::string far = "move_joints 1.5 -0.3 0.5 -1.5 0.5 2.0 0.0 ";
  for (const char* duration : {"0.001", "1e-300", "0.05"}) {
    const std::string reply = session.sendCommand(far + duration);
    INFO(far << duration << " -> " << reply);
    CHECK(startsWith(reply, "error move_joints: q"));
    CHECK((contains(reply, "peak velocity") || contains(reply, "peak acceleration")));
  }
  // Outside the joint range (the board's, itself within the URDF's): refused by the parser.
  const std::string beyond = session.sendCommand("move_joints 3.5 -0.785 0 -2.356 0 1.571 0.785 5");
  INFO(beyond);
  CHECK(startsWith(beyond, "error move_joints: q1 = 3.5"));
  // The same target over a duration within every limit is accepted and leaves the arm normal.
  const auto state = session.robotState();
  REQUIRE(state);
  char small[160];
  std::snprintf(small, sizeof small, "move_joints %.5f %.5f %.5f %.5f %.5f %.5f %.5f 2.0",
                state->q[0] + 0.05, state->q[1], state->q[2], state->q[3], state->q[4], state->q[5],
                state->q[6]);
  const std::string ok = session.sendCommand(small);
  INFO(ok);
  CHECK(startsWith(ok, "ok move_joints"));
  session.waitUntilSimTime(3.0);
  const std::string status = session.sendCommand("status");
  INFO(status);
  CHECK(contains(status, "safety=normal"));
  session.finish();
}

TEST_CASE("process: contact from the start posture is refused with the reason, nothing changes",
          "[multiprocess][operator_safety]") {
  SimSessionOptions options = sessionOptions(3.0);
  options.sim_args = {"--start", "posture"};
  SimSession session(options);
  session.waitUntilSimTime(0.3);
  REQUIRE(startsWith(session.sendCommand("reset"), "ok reset"));
  REQUIRE(startsWith(session.sendCommand("hold"), "ok hold"));
  const std::string reply = session.sendCommand("contact -0.004");
  INFO(reply);
  CHECK(startsWith(reply, "error contact: "));
  session.waitUntilSimTime(1.5);
  const std::string status = session.sendCommand("status");
  INFO(status);
  CHECK(contains(status, "mode=hold"));
  CHECK(contains(status, "safety=normal"));
  CHECK(contains(status, "torque=on"));
  session.finish();
}

TEST_CASE("process: a supervisor that falls silent in contact ends in a category-1 stop",
          "[multiprocess][operator_safety]") {
  SimSession session(sessionOptions(6.0));
  resetHoldContact(session, 0.5);
  session.stopKeepalive();
  session.waitUntilSimTime(4.5);  // the board's command age is 0.5 s
  const std::string status = session.sendCommand("status");
  INFO(status);
  CHECK(contains(status, "safety=stop1"));
  const auto outcome = session.finish();
  CHECK(contains(outcome.control_stdout, "safety_event command_age"));
}
