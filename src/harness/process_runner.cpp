#include "harness/process_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "harness/board_variant.hpp"
#include "ipc/mesh_channel_layout.hpp"
#include "orchestrator/command_client.hpp"
#include "orchestrator/orchestrator_error.hpp"
#include "orchestrator/process.hpp"
#include "orchestrator/scratch_space.hpp"
#include "orchestrator/sim_session.hpp"

namespace ius::harness {

namespace {

using orchestrator::ChildProcess;

double wallNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string format(const char* fmt, double value) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, value);
  return text;
}

// The token after "key=" in a status line ("" if absent).
std::string statusField(const std::string& status, const std::string& key) {
  const std::size_t at = status.find(" " + key + "=");
  const std::size_t start =
      at == std::string::npos ? (status.rfind(key + "=", 0) == 0 ? 0 : std::string::npos) : at + 1;
  if (start == std::string::npos) return "";
  const std::size_t value = start + key.size() + 1;
  return status.substr(value, status.find(' ', value) - value);
}

// A raw client of the command socket: connects, and writes without ever reading.
class RawClient {
 public:
  explicit RawClient(const std::string& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
    if (fd_ < 0 || ::connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      close();
    }
  }
  ~RawClient() { close(); }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;
  bool connected() const { return fd_ >= 0; }
  // Writes what it can without blocking; the bytes written.
  std::size_t write(const std::string& text) {
    if (fd_ < 0) return 0;
    const ssize_t n = ::send(fd_, text.data(), text.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

// Flips the published mesh slot's payload and bumps its version: a new mesh whose checksum
// cannot match (a writer that crashed mid-copy, a scribbler). False if the region is missing.
bool corruptMeshRegion(const std::string& shm_name, std::string& note) {
  const int fd = ::shm_open(shm_name.c_str(), O_RDWR, 0);
  if (fd < 0) {
    note = "mesh region '" + shm_name + "' not found: " + std::strerror(errno);
    return false;
  }
  const off_t size = ::lseek(fd, 0, SEEK_END);
  void* base =
      ::mmap(nullptr, static_cast<std::size_t>(size), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (base == MAP_FAILED) {
    note = "mesh region '" + shm_name + "': mmap failed";
    return false;
  }
  auto* header = static_cast<ipc::MeshChannelHeader*>(base);
  ipc::MeshSlotHeader* slot =
      ipc::meshSlot(base, header->published_slot.load(), header->slot_bytes.load());
  double* vertices = ipc::meshSlotVertices(slot);
  slot->sequence.fetch_add(1);
  vertices[0] += 0.25;  // a scribbled coordinate
  slot->mesh_version.fetch_add(1);
  slot->sequence.fetch_add(1);
  header->publish_count.fetch_add(1);
  note = "mesh region '" + shm_name + "': published slot scribbled, version bumped";
  ::munmap(base, static_cast<std::size_t>(size));
  return true;
}

struct ReplyCheck {
  ScenarioResult& r;
  void operator()(const Step& step, const std::string& line, const std::string& reply) const {
    r.replies.push_back(format("%.3f", step.at_s) + " " + line + " -> " + reply);
    if (step.reply_prefix) {
      r.expect(reply.rfind(*step.reply_prefix, 0) == 0, "reply to '" + line + "' is '" + reply +
                                                            "', expected it to start with '" +
                                                            *step.reply_prefix + "'");
    }
    for (const std::string& part : step.reply_contains) {
      r.expect(contains(reply, part),
               "reply to '" + line + "' is '" + reply + "', expected '" + part + "' in it");
    }
  }
};

std::string safeSend(const std::string& socket, const std::string& line, double timeout_s = 10.0) {
  try {
    return orchestrator::sendCommandLine(socket, line, timeout_s);
  } catch (const std::exception& e) {
    return std::string("(no reply: ") + e.what() + ")";
  }
}

std::string stateOf(const std::string& status) {
  return statusField(status, "state") + "/" + statusField(status, "safety") + "/" +
         statusField(status, "mode") + "/" + statusField(status, "torque");
}

// Lines that must be refused, naming the command (malformed) or the field and value (range).
const std::vector<std::string> kMalformed{
    "frobnicate",           "contact",     "contact abc", "move_joints 1 2", "hold now please",
    "\x01\x02\x7f garbage", "raster 1 2 3"};
const std::vector<std::string> kOutOfRange{"contact -0.5", "move_joints 9 0 0 0 0 0 0 5",
                                           "approach 0 0 5", "raster 0 0 1 0.01 0.002 0.01",
                                           "move_joints 0 -0.785 0 -2.356 0 1.571 0.785 -1"};

void judgeEnd(const Scenario& s, ScenarioResult& r, const std::string& last_status,
              const orchestrator::SessionOutcome* outcome, const std::string& control_out,
              const std::string& control_err, std::optional<int> control_exit) {
  const Expectations& x = s.expect;
  for (const std::string& part : x.status_contains) {
    r.expect(contains(last_status, part), "last status '" + last_status + "' lacks '" + part + "'");
  }
  for (const std::string& part : x.control_stdout_contains) {
    r.expect(contains(control_out, part), "ius-control's stdout lacks '" + part + "'");
  }
  for (const std::string& part : x.control_stdout_absent) {
    r.expect(!contains(control_out, part), "ius-control's stdout has '" + part + "'");
  }
  for (const std::string& part : x.control_stderr_contains) {
    r.expect(contains(control_err, part), "ius-control's stderr lacks '" + part + "'");
  }
  if (x.control_exit) {
    r.expect(control_exit.has_value() && *control_exit == *x.control_exit,
             "ius-control exit " +
                 (control_exit ? std::to_string(*control_exit) : std::string("(none)")) +
                 ", expected " + std::to_string(*x.control_exit));
  }
  if (x.sim_brakes && outcome) {
    const bool has = outcome->sim.has("sim_brakes");
    const double brakes = has ? outcome->sim.number("sim_brakes") : -1.0;
    r.figure("sim_brakes", brakes);
    r.expect(has && brakes == *x.sim_brakes, "ius-sim's sim_brakes " + format("%g", brakes) +
                                                 ", expected " + format("%g", *x.sim_brakes));
  }
  std::istringstream lines(control_out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("safety_event ", 0) == 0) r.events.push_back(line.substr(13));
  }
}

ScenarioResult runReversed(const Scenario& s, const RunContext& context,
                           const std::string& board_dir, ScenarioResult r) {
  orchestrator::ScratchSpace scratch("ius-harness-rev");
  const std::string& token = scratch.token();
  const std::string socket = scratch.path("control.sock");
  std::vector<std::string> control_args{context.control_binary,
                                        "--board",
                                        board_dir,
                                        "--sim-clock",
                                        token,
                                        "--bus-prefix",
                                        token + "_",
                                        "--mesh-shm",
                                        "/" + token + "-mesh",
                                        "--state-shm",
                                        "/" + token + "-state",
                                        "--socket",
                                        socket,
                                        "--log",
                                        scratch.path("rt.log"),
                                        "--stats",
                                        scratch.path("stats.txt"),
                                        "--tare-file",
                                        scratch.path("tare.txt"),
                                        "--no-rt"};
  ChildProcess control =
      ChildProcess::spawn(control_args, scratch.path("control.out"), scratch.path("control.err"));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  r.expect(control.running(), "ius-control did not wait for its simulator");
  std::vector<std::string> sim_args{context.sim_binary,
                                    "--board",
                                    board_dir,
                                    "--duration",
                                    std::to_string(s.duration_s),
                                    "--clock",
                                    token,
                                    "--bus-prefix",
                                    token + "_",
                                    "--mesh-shm",
                                    "/" + token + "-mesh"};
  ChildProcess sim =
      ChildProcess::spawn(sim_args, scratch.path("sim.out"), scratch.path("sim.err"));
  const double attach_start = wallNowS();
  std::string status;
  while (wallNowS() - attach_start < 60.0) {
    status = safeSend(socket, "status", 1.0);
    if (status.rfind("mode=", 0) == 0 || contains(status, "state=")) break;
    if (!control.running()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  r.figure("attach_s", wallNowS() - attach_start, "s");
  ReplyCheck check{r};
  for (const Step& step : s.timeline) {
    if (!step.command.empty()) {
      check(step, step.command, safeSend(socket, step.command));
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
  }
  const std::string last_status = safeSend(socket, "status", 2.0);
  r.replies.push_back("end status -> " + last_status);
  ::kill(control.pid(), SIGTERM);
  const auto control_exit = control.wait(30.0);
  if (!control_exit) control.kill();
  const auto sim_exit = sim.wait(60.0 + s.duration_s);
  if (!sim_exit) sim.kill();
  judgeEnd(s, r, last_status, nullptr, slurp(scratch.path("control.out")),
           slurp(scratch.path("control.err")), control_exit);
  r.figure("control_exit", control_exit ? *control_exit : -1);
  r.figure("sim_exit", sim_exit ? *sim_exit : -1);
  return r;
}

}  // namespace

ScenarioResult runProcesses(const Scenario& s, const RunContext& context) {
  ScenarioResult r = resultFor(s);
  const double wall_start = wallNowS();
  std::string board_dir = (std::filesystem::path(context.source_dir) / s.board_dir).string();
  if (!s.board_edits.empty()) {
    const std::filesystem::path variant =
        std::filesystem::path(context.scratch_dir) / ("board-" + s.name);
    std::filesystem::remove_all(variant);
    writeBoardVariant(board_dir, s.board_edits, variant);
    board_dir = variant.string();
  }
  try {
    if (s.start_order == "reversed") {
      r = runReversed(s, context, board_dir, r);
      r.wall_s = wallNowS() - wall_start;
      r.figure("wall_s", r.wall_s, "s");
      r.passed = r.failures.empty();
      return r;
    }
    orchestrator::SimSessionOptions options;
    options.sim_binary = context.sim_binary;
    options.control_binary = context.control_binary;
    options.board_dir = board_dir;
    options.duration_s = s.duration_s;
    orchestrator::SimSession session(options);
    const std::string socket = session.socketPath();
    ReplyCheck check{r};
    bool control_gone = false;
    std::optional<int> control_exit;
    for (const Step& step : s.timeline) {
      // With ius-control down the session cannot wait on simulated time (it checks both
      // processes): only a restart can follow, at once.
      if (!control_gone) session.waitUntilSimTime(step.at_s);
      if (!step.command.empty()) {
        const std::string before = step.state_unchanged ? safeSend(socket, "status") : "";
        check(step, step.command, safeSend(socket, step.command));
        if (step.state_unchanged) {
          const std::string after = safeSend(socket, "status");
          r.expect(stateOf(before) == stateOf(after),
                   "'" + step.command + "' changed the state: " + stateOf(before) + " -> " +
                       stateOf(after));
        }
        continue;
      }
      const std::string& f = step.fault;
      const double signal_wall = wallNowS();
      auto waitControl = [&](double timeout_s) {
        control_exit = session.control().wait(timeout_s);
        control_gone = control_exit.has_value();
        if (control_exit) r.figure("control_exit_s", wallNowS() - signal_wall, "s");
        r.figure("control_exit", control_exit ? *control_exit : -1);
      };
      const double exit_bound = s.expect.control_exit_within_s.value_or(30.0);
      if (f == "sigterm_control" || f == "sigint_control") {
        ::kill(session.control().pid(), f == "sigterm_control" ? SIGTERM : SIGINT);
        waitControl(exit_bound);
      } else if (f == "kill9_control") {
        ::kill(session.control().pid(), SIGKILL);
        waitControl(10.0);
      } else if (f == "kill9_sim" || f == "sigterm_sim") {
        ::kill(session.sim().pid(), f == "kill9_sim" ? SIGKILL : SIGTERM);
        waitControl(exit_bound);
        break;  // the simulated clock is gone: no later step can run
      } else if (f == "restart_control") {
        session.restartControl();
        control_gone = false;
      } else if (f == "stop_keepalive") {
        session.stopKeepalive();
      } else if (f == "socket_malformed" || f == "socket_out_of_range") {
        const std::vector<std::string>& lines = f == "socket_malformed" ? kMalformed : kOutOfRange;
        const std::string before = safeSend(socket, "status");
        int refused = 0;
        for (const std::string& line : lines) {
          const std::string reply = safeSend(socket, line);
          r.replies.push_back(format("%.3f", step.at_s) + " " + line + " -> " + reply);
          refused += reply.rfind("error ", 0) == 0;
          r.expect(reply.rfind("error ", 0) == 0, "'" + line + "' was not refused: " + reply);
          if (f == "socket_out_of_range") {
            // The reply names the command and the value it refused.
            const std::string command = line.substr(0, line.find(' '));
            r.expect(contains(reply, command),
                     "the refusal of '" + line + "' does not name " + command);
          }
        }
        r.figure("lines_refused", refused);
        const std::string after = safeSend(socket, "status");
        r.expect(stateOf(before) == stateOf(after),
                 "hostile lines changed the state: " + stateOf(before) + " -> " + stateOf(after));
      } else if (f == "socket_flood" || f == "socket_slow_reader" || f == "socket_idle") {
        std::vector<std::unique_ptr<RawClient>> clients;
        const int n = f == "socket_idle" ? std::max(step.count, 10) : std::max(step.count, 1);
        for (int i = 0; i < (f == "socket_idle" ? n : 1); ++i) {
          clients.push_back(std::make_unique<RawClient>(socket));
        }
        if (f == "socket_flood") {
          std::string flood;
          for (int i = 0; i < n; ++i) flood += "hold\n";
          std::size_t sent = 0;
          for (int tries = 0; tries < 200 && sent < flood.size(); ++tries)
            sent += clients[0]->write(flood.substr(sent));
          r.figure("flood_bytes", static_cast<double>(sent), "B");
        } else if (f == "socket_slow_reader") {
          std::string lines;
          for (int i = 0; i < n; ++i) lines += "status\n";
          std::size_t sent = 0;
          for (int tries = 0; tries < 200 && sent < lines.size(); ++tries)
            sent += clients[0]->write(lines.substr(sent));
          r.figure("unread_request_bytes", static_cast<double>(sent), "B");
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
        }
        const double sent_at = wallNowS();
        const std::string line = step.detail.empty() ? "stop" : step.detail;
        const std::string reply = safeSend(socket, line, 5.0);
        r.figure(line == "stop" ? "stop_latency_s" : "reply_latency_s", wallNowS() - sent_at, "s");
        check(step, line, reply);
      } else if (f == "mesh_corrupt") {
        std::string note;
        r.expect(corruptMeshRegion("/" + session.clockName() + "-mesh", note), note);
        r.notes.push_back(note);
      }
    }
    std::string last_status;
    if (!control_gone) {
      last_status = safeSend(socket, "status", 2.0);
      r.replies.push_back("end status -> " + last_status);
    }
    const orchestrator::SessionOutcome outcome = session.finish(120.0);
    if (!control_gone) control_exit = outcome.control_exit;
    judgeEnd(s, r, last_status, &outcome, outcome.control_stdout, outcome.control_stderr,
             control_exit);
    r.simulated_s = s.duration_s;
  } catch (const std::exception& e) {
    r.expect(false, std::string("the session failed: ") + e.what());
  }
  r.wall_s = wallNowS() - wall_start;
  r.figure("wall_s", r.wall_s, "s");
  r.passed = r.failures.empty();
  return r;
}

}  // namespace ius::harness
