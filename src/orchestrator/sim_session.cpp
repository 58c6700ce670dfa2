#include "orchestrator/sim_session.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>
#include <utility>

#include "drivers/can/shared_clock.hpp"
#include "orchestrator/command_client.hpp"
#include "orchestrator/orchestrator_error.hpp"

namespace ius::orchestrator {

namespace {

// ius-sim starts its clock at 1 s: time 0 would read as "never" in the frames' stamps.
constexpr double kClockStartS = 1.0;

double wallNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool hasLine(const std::string& text, const std::string& line) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (l == line) return true;
  }
  return false;
}

// The last lines of a process's stderr, for an error message.
std::string tail(const std::string& text, std::size_t max_chars = 1500) {
  if (text.empty()) return "(stderr empty)";
  if (text.size() <= max_chars) return text;
  return "..." + text.substr(text.size() - max_chars);
}

std::string label(const ChildProcess& process) {
  return std::filesystem::path(process.binary()).filename().string() + " ('" + process.binary() +
         "')";
}

// Polls `done` until it holds; false after timeout_s. `check` may throw to end early.
bool waitFor(const std::function<bool()>& done, const std::function<void()>& check,
             double timeout_s) {
  const double deadline = wallNowS() + timeout_s;
  while (!done()) {
    check();
    if (wallNowS() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace

SimSession::SimSession(SimSessionOptions options)
    : scratch_("ius-session"), options_(std::move(options)) {
  const std::string& token = scratch_.token();
  clock_name_ = token;
  bus_prefix_ = token + "_";
  mesh_shm_ = "/" + token + "-mesh";
  state_shm_ = "/" + token + "-state";
  socket_path_ = scratch_.path("control.sock");
  start_wall_s_ = wallNowS();

  std::vector<std::string> sim_args{options_.sim_binary,
                                    "--board",
                                    options_.board_dir,
                                    "--duration",
                                    std::to_string(options_.duration_s),
                                    "--clock",
                                    clock_name_,
                                    "--bus-prefix",
                                    bus_prefix_,
                                    "--mesh-shm",
                                    mesh_shm_};
  // Always gated at the start: the clock stands at 0 s until ius-control has the mesh (an
  // ungated session releases the gate then), so no session reaches its first command before the
  // surface is in, however fast the pair runs.
  sim_args.push_back("--gate");
  sim_args.insert(sim_args.end(), options_.sim_args.begin(), options_.sim_args.end());
  sim_ = ChildProcess::spawn(sim_args, scratch_.path("sim.out"), scratch_.path("sim.err"));
  // ius-sim owns the clock and the buses: ius-control may attach only once they exist.
  if (!waitFor([&] { return hasLine(slurp(scratch_.path("sim.out")), "ready"); },
               [&] { checkRunning("before it was ready"); }, options_.wait_timeout_s)) {
    throw OrchestratorError(label(sim_) + " was not ready within " +
                            std::to_string(options_.wait_timeout_s) +
                            " s; its stderr: " + tail(slurp(scratch_.path("sim.err"))));
  }
  clock_ = std::make_unique<can::SharedClock>(clock_name_);
  startControl();
  {
    gate_ = std::make_unique<SimGate>(clock_name_, options_.wait_timeout_s);
    if (options_.gated) gate_->setHeartbeat(socket_path_, options_.gate_heartbeat_s);
    // Paused at 0 s until ius-control has swapped ius-sim's phantom mesh in: the surface then
    // reaches the RT loop at the same cycle in every run.
    const bool mesh_published = std::find(options_.sim_args.begin(), options_.sim_args.end(),
                                          "--no-mesh") == options_.sim_args.end();
    if (mesh_published &&
        !waitFor(
            [&] {
              const std::string status = sendCommandLine(socket_path_, "status", 1.0);
              const std::size_t at = status.find(" meshes=");
              return at != std::string::npos && std::stoull(status.substr(at + 8)) > 0;
            },
            [&] { checkRunning("before its first mesh was in"); }, options_.wait_timeout_s)) {
      throw OrchestratorError(label(control_) + " did not swap in ius-sim's mesh within " +
                              std::to_string(options_.wait_timeout_s) + " s of wall time");
    }
    if (!options_.gated) {
      gate_->release();
      gate_.reset();
    }
  }
  if (options_.keepalive_s > 0 && !options_.gated) {
    keepalive_ = std::thread([this] {
      while (!keepalive_stop_.load()) {
        try {
          sendCommandLine(socket_path_, "status", 1.0);
        } catch (const OrchestratorError&) {
          // ius-control is down or restarting: the test asserts on that, not this thread.
        }
        std::this_thread::sleep_for(std::chrono::duration<double>(options_.keepalive_s));
      }
    });
  }
}

void SimSession::startControl() {
  const std::string run = std::to_string(control_starts_++);
  std::vector<std::string> control_args{options_.control_binary,
                                        "--board",
                                        options_.board_dir,
                                        "--sim-clock",
                                        clock_name_,
                                        "--bus-prefix",
                                        bus_prefix_,
                                        "--mesh-shm",
                                        mesh_shm_,
                                        "--state-shm",
                                        state_shm_,
                                        "--socket",
                                        socket_path_,
                                        "--log",
                                        scratch_.path("rt.log"),
                                        "--stats",
                                        scratch_.path("stats.txt"),
                                        "--tare-file",
                                        scratch_.path("ft-tare.txt")};
  if (!options_.control_realtime) control_args.push_back("--no-rt");
  // The clock stands still at the gate: ius-control must not take that for a lost simulator
  // (gated: for as long as the orchestrator holds it; ungated: while the mesh goes in).
  control_args.push_back("--sim-lost-after");
  control_args.push_back(std::to_string(options_.gated ? options_.gate_lost_after_s : 10.0));
  if (options_.gated) {
    // A command's answer comes as fast as the gate runs the clock, not the wall clock.
    control_args.push_back("--ack-timeout");
    control_args.push_back(std::to_string(options_.wait_timeout_s));
  }
  control_args.insert(control_args.end(), options_.control_args.begin(),
                      options_.control_args.end());
  const std::string suffix = run == "0" ? "" : "." + run;
  control_ = ChildProcess::spawn(control_args, scratch_.path("control.out" + suffix),
                                 scratch_.path("control.err" + suffix));
  // Ready when it answers on its socket (a stale socket file of a killed one does not count).
  if (!waitFor(
          [&] {
            if (::access(socket_path_.c_str(), F_OK) != 0) return false;
            try {
              return sendCommandLine(socket_path_, "status", 1.0).rfind("status", 0) == 0;
            } catch (const OrchestratorError&) {
              return false;
            }
          },
          [&] { checkRunning("before its command socket was up"); }, options_.wait_timeout_s)) {
    throw OrchestratorError(
        label(control_) + " did not open its command socket '" + socket_path_ + "' within " +
        std::to_string(options_.wait_timeout_s) +
        " s; its stderr: " + tail(slurp(scratch_.path("control.err" + suffix))));
  }
}

void SimSession::restartControl() {
  startControl();
}

void SimSession::stopKeepalive() {
  keepalive_stop_.store(true);
  if (keepalive_.joinable()) keepalive_.join();
}

SimSession::~SimSession() {
  stopKeepalive();
  // The controller first: without it the simulator only waits for its next cycle.
  control_.kill();
  sim_.kill();
}

void SimSession::checkRunning(const std::string& context) {
  for (auto [process, err] : {std::pair{&sim_, "sim.err"}, std::pair{&control_, "control.err"}}) {
    if (process->pid() <= 0) continue;
    if (const auto code = process->poll()) {
      throw OrchestratorError(label(*process) + " exited with code " + std::to_string(*code) + " " +
                              context + "; its stderr: " + tail(slurp(scratch_.path(err))));
    }
  }
}

double SimSession::simTime() const {
  return static_cast<double>(clock_->nowNs()) * 1e-9 - kClockStartS;
}

void SimSession::waitUntilSimTime(double t_s) {
  if (gate_) {
    checkRunning("before simulated time " + std::to_string(t_s) + " s");
    gate_->runTo(t_s);
    return;
  }
  const std::string context = "before simulated time " + std::to_string(t_s) + " s";
  if (!waitFor([&] { return simTime() >= t_s; }, [&] { checkRunning(context); },
               options_.wait_timeout_s)) {
    throw OrchestratorError("simulated time stayed at " + std::to_string(simTime()) +
                            " s, short of " + std::to_string(t_s) + " s, for " +
                            std::to_string(options_.wait_timeout_s) + " s of wall time");
  }
}

std::string SimSession::sendCommand(const std::string& line) const {
  return sendCommandLine(socket_path_, line);
}

std::optional<ipc::RobotStateSample> SimSession::robotState() const {
  const ipc::RobotStateReader reader(state_shm_);
  return reader.latest();
}

void SimSession::collectOutputs(SessionOutcome& outcome) const {
  outcome.wall_s = wallNowS() - start_wall_s_;
  outcome.sim = Figures::parse(slurp(scratch_.path("sim.out")), "ius-sim stdout");
  outcome.control_stdout = slurp(scratch_.path("control.out"));
  outcome.control = Figures::parse(outcome.control_stdout, "ius-control stdout");
  outcome.sim_stderr = slurp(scratch_.path("sim.err"));
  outcome.control_stderr = slurp(scratch_.path("control.err"));
}

SessionOutcome SimSession::finish(double timeout_s) {
  if (gate_) return finishGated(timeout_s);
  SessionOutcome outcome;
  // The supervisor ends the run as an operator would: ius-control's category-1 stop (SIGTERM)
  // against the live plant, then the simulator runs out its duration.
  if (control_.running()) {
    try {
      waitUntilSimTime(options_.duration_s - options_.stop_before_end_s);
    } catch (const OrchestratorError&) {
      // A process ended early: collect what there is.
    }
  }
  // The supervisor stays alive until ius-control has ended: a heartbeat that stopped before the
  // SIGTERM was handled would age past limits.input_age.command_s during the category-1 stop at
  // a few times real time, and trip a command-age stop on top of the operator's.
  outcome.control_exit = control_.stop(30.0);
  stopKeepalive();
  const auto sim_exit = sim_.wait(timeout_s);
  if (!sim_exit) sim_.kill();
  outcome.sim_exit = sim_exit.value_or(-1);
  collectOutputs(outcome);
  return outcome;
}

SessionOutcome SimSession::finishGated(double timeout_s) {
  SessionOutcome outcome;
  // The same end at the same simulated time in every run: the operator's stop through the gate,
  // run until the torque is off, SIGTERM while paused (the RT loop then ends without another
  // cycle), and only then the clock is let go for ius-control's NMT shutdown.
  if (control_.running()) {
    try {
      const double end_s = options_.duration_s - options_.stop_before_end_s;
      if (gate_->simTime() < end_s) gate_->runTo(end_s);
      gate_->command(socket_path_, "stop", options_.control_period_s);
      const double stop_deadline_s = gate_->simTime() + 5.0;
      while (gate_->simTime() < stop_deadline_s &&
             sendCommandLine(socket_path_, "status", 2.0).find(" torque=off") ==
                 std::string::npos) {
        gate_->runFor(0.01);
      }
      ::kill(control_.pid(), SIGTERM);
      waitFor(
          [&] {
            return slurp(scratch_.path("control.err")).find("RT loop ended") != std::string::npos;
          },
          [] {}, std::min(timeout_s, 30.0));
    } catch (const OrchestratorError&) {
      // A process ended early or the clock stuck: collect what there is.
    }
  }
  gate_->release();
  outcome.control_exit = control_.stop(30.0);
  // Without its controller ius-sim would wait for it, then run on alone: end it now.
  outcome.sim_exit = sim_.stop(std::min(timeout_s, 30.0));
  collectOutputs(outcome);
  return outcome;
}

}  // namespace ius::orchestrator
