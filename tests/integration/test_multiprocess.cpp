// Issue 4 item 9: ius-sim and ius-control as real processes (the built binaries), lockstep on
// the simulator's shared clock over the virtual CAN buses. The arm is held, then contact is
// made on the dome through the command socket, for 10 simulated seconds.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/shared_clock.hpp"
#include "ipc/robot_state_channel.hpp"

namespace {

pid_t spawn(const std::vector<std::string>& args, const std::string& out, const std::string& err) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// "name value ..." lines -> the rest of the line by name (first occurrence).
std::map<std::string, std::string> figures(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    if (space == std::string::npos) continue;
    out.emplace(line.substr(0, space), line.substr(space + 1));
  }
  return out;
}

std::string sendCommand(const std::string& socket_path, const std::string& line) {
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof(addr.sun_path), "%s", socket_path.c_str());
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return "connect failed";
  }
  const std::string text = line + "\n";
  if (write(fd, text.data(), text.size()) < 0) {
    close(fd);
    return "write failed";
  }
  char reply[512] = {};
  const ssize_t n = read(fd, reply, sizeof(reply) - 1);
  close(fd);
  return n > 0 ? std::string(reply, static_cast<std::size_t>(n)) : "";
}

int waitExit(pid_t pid, double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
        timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
}

bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  while (!done()) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
        timeout_s) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

struct RunResult {
  std::map<std::string, std::string> sim, control;
  int sim_exit = -1, control_exit = -1;
  double hold_error = 1.0;
};

// Runs both processes for `duration` simulated seconds: hold from 0.5 s; with `contact`, the
// contact command (4 mm into the tissue) at 3 s. The hold error is read from the robot-state
// channel at 2.9 s against the simulator's start posture.
RunResult runProcesses(double duration, bool contact) {
  RunResult result;
  const std::string id = std::to_string(getpid());
  const std::string clock = "mp" + id;
  const std::string prefix = "mp" + id + "_";
  const std::string mesh = "/mp" + id + "-mesh";
  const std::string state = "/mp" + id + "-state";
  const std::string dir = "/tmp/ius-mp-" + id;
  const std::string sock = dir + "/control.sock";
  REQUIRE(std::system(("mkdir -p " + dir).c_str()) == 0);
  const std::string board = std::string(IUS_BOARDS_DIR) + "/sim";

  const pid_t sim = spawn({IUS_SIM_BIN, "--board", board, "--duration", std::to_string(duration),
                           "--clock", clock, "--bus-prefix", prefix, "--mesh-shm", mesh},
                          dir + "/sim.out", dir + "/sim.err");
  REQUIRE(
      waitFor([&] { return slurp(dir + "/sim.out").find("ready") != std::string::npos; }, 120.0));
  const pid_t control =
      spawn({IUS_CONTROL_BIN, "--board", board, "--no-rt", "--sim-clock", clock, "--bus-prefix",
             prefix, "--mesh-shm", mesh, "--state-shm", state, "--socket", sock, "--log",
             dir + "/rt.log", "--stats", dir + "/stats.txt"},
            dir + "/control.out", dir + "/control.err");

  ius::can::SharedClock sim_clock(clock);
  const auto sim_time = [&] { return static_cast<double>(sim_clock.nowNs()) * 1e-9 - 1.0; };
  // Hold from the start; 2 simulated seconds later, contact 4 mm into the tissue.
  REQUIRE(waitFor([&] { return access(sock.c_str(), F_OK) == 0 && sim_time() > 0.5; }, 120.0));
  CHECK(sendCommand(sock, "hold").rfind("ok", 0) == 0);
  REQUIRE(waitFor([&] { return sim_time() > 2.9; }, 120.0));
  std::optional<ius::ipc::RobotStateSample> held;
  {
    ius::ipc::RobotStateReader reader(state);
    held = reader.latest();
  }
  if (contact) {
    REQUIRE(waitFor([&] { return sim_time() > 3.0; }, 120.0));
    CHECK(sendCommand(sock, "contact -0.004").rfind("ok", 0) == 0);
  }

  result.sim_exit = waitExit(sim, 300.0);
  kill(control, SIGTERM);
  result.control_exit = waitExit(control, 30.0);
  result.sim = figures(slurp(dir + "/sim.out"));
  result.control = figures(slurp(dir + "/control.out"));
  if (held && result.sim.count("sim_q_start")) {
    std::istringstream start(result.sim.at("sim_q_start"));
    result.hold_error = 0.0;
    for (int i = 0; i < 7; ++i) {
      double q0 = 0.0;
      start >> q0;
      result.hold_error = std::max(result.hold_error, std::abs(held->q[i] - q0));
    }
  }
  UNSCOPED_INFO("sim.err: " << slurp(dir + "/sim.err"));
  UNSCOPED_INFO("control.err: " << slurp(dir + "/control.err"));
  UNSCOPED_INFO("control.out: " << slurp(dir + "/control.out"));
  std::system(("rm -rf " + dir).c_str());
  return result;
}

void checkRun(const RunResult& r, double duration) {
  CHECK(r.sim_exit == 0);
  CHECK(r.control_exit == 0);
  REQUIRE(r.sim.count("sim_time_s"));
  CHECK(std::stod(r.sim.at("sim_time_s")) == Approx(duration));
  REQUIRE(r.control.count("safety_events"));
  CHECK(std::stoll(r.control.at("safety_events")) == 0);
  CHECK(std::stoll(r.control.at("master_events")) == 0);
  CHECK(r.control.at("safety_state") == "normal");
  CHECK(r.hold_error < 0.005);
  // Step overruns are wall-clock figures (reported, asserted by the bench, not here).
  std::printf(
      "multi-process: hold error %.2e rad, contact force %s, overruns %s, step max %s, "
      "wall %s\n",
      r.hold_error, r.control.at("contact_force_n").c_str(), r.control.at("overruns").c_str(),
      r.control.at("step_time_max_us").c_str(), r.sim.at("sim_wall_s").c_str());
}

}  // namespace

TEST_CASE("multi-process: ius-sim and ius-control hold the arm in lockstep over the buses",
          "[multiprocess]") {
  const RunResult r = runProcesses(4.0, false);
  checkRun(r, 4.0);
  CHECK(std::stod(r.control.at("contact_force_n")) < 0.3);
}

TEST_CASE("multi-process: hold, then contact on the dome for 10 simulated seconds",
          "[multiprocess]") {
  const RunResult r = runProcesses(10.0, true);
  checkRun(r, 10.0);
  CHECK(std::stod(r.control.at("contact_force_n")) > 0.3);
}
