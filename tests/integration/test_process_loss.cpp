// Issue 10, "losing the other side", with the built binaries as real processes:
//   item 11: ius-sim killed under a running ius-control; ius-control started before ius-sim
//            and then stopped with SIGTERM;
//   item 12: ius-control killed with the probe in tissue: the drives' own SYNC-loss reaction
//            (torque off, brake, EMCY) on the plant that runs on without it;
//   item 23: ius-sim's clocks and virtual buses gone from /dev/shm after every exit;
//   item 24: ius-sim's command line (--help, bad arguments).
// Wall-time bounds here are generous liveness limits (a process that hangs fails the test), not
// measured timings.
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "board/board.hpp"
#include "drivers/can/shared_clock.hpp"
#include "drivers/can/virtual_bus.hpp"
#include "orchestrator/figures.hpp"
#include "orchestrator/process.hpp"
#include "orchestrator/scratch_space.hpp"
#include "orchestrator/sim_session.hpp"

namespace {

using ius::orchestrator::ChildProcess;
using ius::orchestrator::Figures;
using ius::orchestrator::ScratchSpace;
using ius::orchestrator::SimSession;
using ius::orchestrator::SimSessionOptions;

const std::string kBoardDir = std::string(IUS_BOARDS_DIR) + "/sim";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

double wallNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU seconds (user + system) process `pid` has used so far.
double cpuSeconds(pid_t pid) {
  std::istringstream stat(slurp("/proc/" + std::to_string(pid) + "/stat"));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 1; i <= 15 && stat >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// The /dev/shm objects of ius-sim's clocks and virtual buses for this clock name and prefix.
std::vector<std::string> simObjects(const std::string& clock, const std::string& bus_prefix) {
  std::vector<std::string> names{ius::can::SharedClock::shmObjectName(clock),
                                 ius::can::SharedClock::shmObjectName(clock + "_done")};
  for (const auto& bus : ius::board::loadBoard(kBoardDir).buses) {
    if (bus.driver == ius::board::BusDriver::kVirtual) {
      names.push_back(ius::can::VirtualBusPort::shmObjectName(bus_prefix + bus.interface));
    }
  }
  return names;
}

std::vector<std::string> existing(const std::vector<std::string>& objects) {
  std::vector<std::string> found;
  for (const auto& o : objects) {
    if (std::filesystem::exists("/dev/shm" + o)) found.push_back(o);
  }
  return found;
}

// Every /dev/shm entry whose name contains `token`.
std::vector<std::string> shmWithToken(const std::string& token) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm")) {
    const std::string name = entry.path().filename().string();
    if (name.find(token) != std::string::npos) found.push_back(name);
  }
  return found;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += n + " ";
  return text.empty() ? "(none)" : text;
}

SimSessionOptions sessionOptions(double duration_s) {
  SimSessionOptions options;
  options.sim_binary = IUS_SIM_BIN;
  options.control_binary = IUS_CONTROL_BIN;
  options.board_dir = kBoardDir;
  options.duration_s = duration_s;
  return options;
}

// ius-sim alone (no controller), until its "ready".
ChildProcess startSimAlone(const ScratchSpace& scratch, const std::vector<std::string>& extra) {
  std::vector<std::string> args{IUS_SIM_BIN,
                                "--board",
                                kBoardDir,
                                "--clock",
                                scratch.token(),
                                "--bus-prefix",
                                scratch.token() + "_",
                                "--mesh-shm",
                                "/" + scratch.token() + "-mesh"};
  args.insert(args.end(), extra.begin(), extra.end());
  ChildProcess sim = ChildProcess::spawn(args, scratch.path("sim.out"), scratch.path("sim.err"));
  const double deadline = wallNowS() + 120.0;
  while (slurp(scratch.path("sim.out")).find("ready\n") == std::string::npos) {
    if (!sim.running() || wallNowS() > deadline) {
      FAIL("ius-sim was not ready; stderr: " << slurp(scratch.path("sim.err")));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return sim;
}

int runSim(const std::vector<std::string>& args, std::string& out, std::string& err) {
  ScratchSpace scratch("ius-sim-cli");
  std::vector<std::string> argv{IUS_SIM_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess sim = ChildProcess::spawn(argv, scratch.path("out"), scratch.path("err"));
  const auto code = sim.wait(60.0);
  out = slurp(scratch.path("out"));
  err = slurp(scratch.path("err"));
  return code.value_or(-1);
}

}  // namespace

TEST_CASE("process loss: ius-control killed in contact - the drives brake by themselves",
          "[multiprocess][loss]") {
  SimSession session(sessionOptions(60.0));  // ius-sim ends 3 s (simulated) after the loss
  session.waitUntilSimTime(0.5);
  const std::string reset_reply = session.sendCommand("reset");
  UNSCOPED_INFO("reset: " << reset_reply);
  REQUIRE(session.sendCommand("hold").rfind("ok", 0) == 0);
  session.waitUntilSimTime(3.0);
  REQUIRE(session.sendCommand("contact -0.004").rfind("ok", 0) == 0);
  session.waitUntilSimTime(7.0);  // in the tissue, at the contact depth
  REQUIRE(::kill(session.control().pid(), SIGKILL) == 0);

  const auto outcome = session.finish(120.0);
  UNSCOPED_INFO("sim.err: " << outcome.sim_stderr);
  UNSCOPED_INFO("sim.out: " << slurp(session.dir() + "/sim.out"));
  const Figures& sim = outcome.sim;
  CHECK(outcome.sim_exit == 0);
  CHECK(outcome.control_exit == 128 + SIGKILL);
  REQUIRE(sim.has("sim_controller_lost"));
  CHECK(sim.number("sim_controller_lost") == 1);
  // It ran on without the controller for 3 simulated seconds after the loss.
  CHECK(sim.number("sim_time_s") >= sim.number("sim_controller_lost_at_s") + 3.0 - 1.0 - 0.01);
  CHECK(sim.number("sim_brakes") == 1);
  // Every drive saw the SYNC stop and reacted within its 20-period (20 ms) timeout, plus the
  // poll and plant-step granularity.
  CHECK(sim.number("sim_drives_lost_master") == 7);
  REQUIRE(sim.has("sim_drive_reaction_s"));
  CHECK(sim.number("sim_drive_reaction_s") > 0.019);
  CHECK(sim.number("sim_drive_reaction_s") < 0.0225);
  CHECK(sim.text("sim_drive_loss").find("cause sync") != std::string::npos);
  // CiA 301 0x8100 (communication): a SYNC loss, not a heartbeat error (issue 16 item 7).
  CHECK(sim.text("sim_drive_loss").find("emcy 0x8100") != std::string::npos);
  // The probe was in the tissue, is held still by the brakes and presses no harder.
  const double force_at_loss = sim.number("sim_contact_force_at_loss_n");
  CHECK(force_at_loss > 0.1);
  CHECK(sim.number("sim_contact_force_max_after_loss_n") <= force_at_loss * 1.05 + 0.02);
  CHECK(sim.number("sim_contact_force_n") <= force_at_loss * 1.05 + 0.02);
  CHECK(sim.number("sim_probe_drift_max_after_loss_m") < 0.001);
  std::printf(
      "ius-control killed in contact: drives braked %.1f ms after its last cycle, force %.3f N "
      "at loss, %.3f N max after, %.3f N at the end, probe drift %.3f mm (max %.3f mm)\n",
      sim.number("sim_drive_reaction_s") * 1e3, force_at_loss,
      sim.number("sim_contact_force_max_after_loss_n"), sim.number("sim_contact_force_n"),
      sim.number("sim_probe_drift_after_loss_m") * 1e3,
      sim.number("sim_probe_drift_max_after_loss_m") * 1e3);
}

TEST_CASE("process loss: ius-sim killed - ius-control names the lost trigger and exits non-zero",
          "[multiprocess][loss]") {
  SimSession session(sessionOptions(60.0));
  session.waitUntilSimTime(1.0);
  session.sendCommand("reset");
  session.sendCommand("hold");
  session.waitUntilSimTime(1.5);
  const pid_t control = session.control().pid();
  REQUIRE(::kill(session.sim().pid(), SIGKILL) == 0);
  const double cpu_at_kill = cpuSeconds(control), wall_at_kill = wallNowS();
  // No busy wait for the dead simulator: over the next second, well below one core.
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const double cpu_share = (cpuSeconds(control) - cpu_at_kill) / (wallNowS() - wall_at_kill);
  // It ends by itself (the trigger's bound is 2 s), reporting which trigger it lost.
  const auto exit_code = session.control().wait(30.0);
  const std::string control_err = slurp(session.dir() + "/control.err");
  UNSCOPED_INFO("control.err: " << control_err);
  UNSCOPED_INFO("ius-control CPU share while its simulator was dead: " << cpu_share);
  CHECK(cpu_share < 0.3);
  REQUIRE(exit_code.has_value());
  CHECK(*exit_code != 0);
  CHECK(*exit_code < 128);  // its own exit, not a signal
  CHECK_THAT(control_err,
             Catch::Contains("'" + session.clockName() + "'") && Catch::Contains("gone or hung"));
  std::printf("ius-sim killed: ius-control CPU share %.3f while waiting, exit code %d\n", cpu_share,
              *exit_code);
  session.finish(30.0);
}

TEST_CASE("process loss: ius-control started before ius-sim ends on SIGTERM and leaves no shm",
          "[multiprocess][loss]") {
  ScratchSpace scratch("ius-loss");
  const std::string& token = scratch.token();
  std::vector<std::string> args{IUS_CONTROL_BIN,
                                "--board",
                                kBoardDir,
                                "--sim-clock",
                                token,
                                "--bus-prefix",
                                token + "_",
                                "--mesh-shm",
                                "/" + token + "-mesh",
                                "--state-shm",
                                "/" + token + "-state",
                                "--socket",
                                scratch.path("control.sock"),
                                "--log",
                                scratch.path("rt.log"),
                                "--stats",
                                scratch.path("stats.txt"),
                                "--no-rt"};
  ChildProcess control =
      ChildProcess::spawn(args, scratch.path("control.out"), scratch.path("control.err"));
  // No ius-sim: it waits for the clock (the board, model and I/O set-up come first).
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  REQUIRE(control.running());
  REQUIRE(::kill(control.pid(), SIGTERM) == 0);
  const auto exit_code = control.wait(10.0);
  const std::string err = slurp(scratch.path("control.err"));
  UNSCOPED_INFO("control.err: " << err);
  const auto left = shmWithToken(token);
  if (!exit_code) control.kill();
  REQUIRE(exit_code.has_value());
  CHECK(*exit_code < 128);  // handled the signal: not killed by it
  CHECK_THAT(err, Catch::Contains(token));
  CHECK(left.empty());
  INFO("left in /dev/shm: " << joined(left));
  std::printf("ius-control before ius-sim, SIGTERM: exit %d, left in /dev/shm: %s\n", *exit_code,
              joined(left).c_str());
}

TEST_CASE("process loss: ius-sim removes its clocks and buses after a full session",
          "[multiprocess][shm]") {
  SimSession session(sessionOptions(1.0));
  const auto objects = simObjects(session.clockName(), session.clockName() + "_");
  CHECK(existing(objects).size() == objects.size());  // there while it runs
  const auto outcome = session.finish(120.0);
  CHECK(outcome.sim_exit == 0);
  const auto left = existing(objects);
  CHECK(left.empty());
  INFO("left: " << joined(left));
  std::printf("after a session: ius-sim objects left %s; every object with the token: %s\n",
              joined(left).c_str(), joined(shmWithToken(session.clockName())).c_str());
}

TEST_CASE("process loss: ius-sim removes its clocks and buses on SIGTERM or SIGINT or an error",
          "[shm]") {
  for (const int signal : {SIGTERM, SIGINT, 0}) {
    ScratchSpace scratch("ius-sim-shm");
    const auto objects = simObjects(scratch.token(), scratch.token() + "_");
    // Signal 0: no controller ever comes, ius-sim gives up after --wait (exit 1).
    ChildProcess sim = startSimAlone(scratch, {"--wait", signal == 0 ? "0.3" : "60"});
    CHECK(existing(objects).size() == objects.size());
    if (signal != 0) REQUIRE(::kill(sim.pid(), signal) == 0);
    const auto code = sim.wait(30.0);
    REQUIRE(code.has_value());
    CHECK(*code == (signal == 0 ? 1 : 0));
    const auto left = existing(objects);
    INFO("signal " << signal << ", left: " << joined(left));
    CHECK(left.empty());
  }
}

TEST_CASE("ius-sim command line: --help exits 0 and bad arguments exit 2", "[cli]") {
  std::string out, err;
  CHECK(runSim({"--help"}, out, err) == 0);
  CHECK_THAT(out, Catch::Contains("--duration") && Catch::Contains("--controller-timeout"));
  CHECK(runSim({"--duration", "abc"}, out, err) == 2);
  CHECK_THAT(err, Catch::Contains("--duration"));
  CHECK(runSim({"--duration", "-1"}, out, err) == 2);
  CHECK(runSim({"--start", "sideways"}, out, err) == 2);
  CHECK(runSim({"--no-such-option"}, out, err) == 2);
  CHECK(runSim({"--duration"}, out, err) == 2);
  CHECK(runSim({"--silence-at", "1"}, out, err) == 2);  // needs --silence-node
  // --check runs every start-up check, prints each and fails on any FAIL.
  CHECK(runSim({"--check", "--board", kBoardDir}, out, err) == 0);
  CHECK_THAT(out, Catch::Contains("bus.arm_a ok") && Catch::Contains("model ok"));
  CHECK(runSim({"--check", "--board", "/nonexistent-board"}, out, err) == 1);
  CHECK_THAT(out, Catch::Contains("board FAIL"));
}
