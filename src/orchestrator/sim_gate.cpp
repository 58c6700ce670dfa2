#include "orchestrator/sim_gate.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "drivers/can/shared_clock.hpp"
#include "orchestrator/command_client.hpp"
#include "orchestrator/orchestrator_error.hpp"

namespace ius::orchestrator {

namespace {

// ius-sim's clock starts at 1 s (src/apps/sim/main.cpp): simulated time 0.
constexpr std::int64_t kClockStartNs = can::kNsPerS;

double wallNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string seconds(std::int64_t clock_ns) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6f s", static_cast<double>(clock_ns - kClockStartNs) * 1e-9);
  return text;
}

std::uint64_t field(const std::string& status_line, const std::string& key) {
  const std::string token = " " + key + "=";
  const std::size_t at = status_line.find(token);
  if (at == std::string::npos) {
    throw OrchestratorError("status reply has no " + key + "= field: '" + status_line + "'");
  }
  return std::stoull(status_line.substr(at + token.size()));
}

// One connection that sends a line and is read without blocking: the gate runs the clock
// until its reply comes.
class PendingReply {
 public:
  PendingReply(const std::string& socket_path, const std::string& line)
      : path_(socket_path), line_(line) {
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    if (socket_path.size() >= sizeof(address.sun_path)) {
      throw OrchestratorError("command socket '" + socket_path + "': path too long");
    }
    std::memcpy(address.sun_path, socket_path.c_str(), socket_path.size() + 1);
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) fail("socket", errno);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
      fail("connect", errno);
    }
    const std::string text = line + "\n";
    for (std::size_t sent = 0; sent < text.size();) {
      const ssize_t n = ::send(fd_, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail("sending", errno);
      sent += static_cast<std::size_t>(n);
    }
  }
  ~PendingReply() {
    if (fd_ >= 0) ::close(fd_);
  }
  PendingReply(const PendingReply&) = delete;
  PendingReply& operator=(const PendingReply&) = delete;

  // True once the whole reply line is in (waits up to wait_ms for more bytes).
  bool ready(int wait_ms) {
    if (complete()) return true;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, wait_ms) <= 0) return false;
    char buffer[512];
    const ssize_t n = ::recv(fd_, buffer, sizeof(buffer), MSG_DONTWAIT);
    if (n == 0) {
      throw OrchestratorError("command socket '" + path_ + "' closed before replying to '" + line_ +
                              "' (received '" + received_ + "')");
    }
    if (n > 0) received_.append(buffer, static_cast<std::size_t>(n));
    return complete();
  }
  std::string reply() const { return received_.substr(0, received_.find('\n')); }

 private:
  bool complete() const { return received_.find('\n') != std::string::npos; }
  [[noreturn]] void fail(const char* what, int error) {
    throw OrchestratorError("command socket '" + path_ + "': " + what + " '" + line_ +
                            "': " + std::strerror(error));
  }
  std::string path_, line_, received_;
  int fd_ = -1;
};

std::string firstWord(const std::string& line) {
  std::istringstream in(line);
  std::string word;
  in >> word;
  return word;
}

}  // namespace

GateStatus GateStatus::parse(const std::string& status_line) {
  GateStatus status;
  status.queued = field(status_line, "queued");
  status.results = field(status_line, "results");
  status.stops = field(status_line, "stops");
  return status;
}

SimGate::SimGate(const std::string& clock_name, double wall_timeout_s)
    : clock_name_(clock_name), timeout_s_(wall_timeout_s) {
  const auto never = [] { return false; };
  for (auto [slot, name] : {std::pair{&clock_, clock_name}, std::pair{&done_, clock_name + "_done"},
                            std::pair{&gate_, clock_name + "_gate"}}) {
    try {
      *slot = can::SharedClock::openWhenReady(name, wall_timeout_s, never);
    } catch (const std::exception& error) {
      throw OrchestratorError(
          "sim gate on clock '" + clock_name + "': " + error.what() +
          (name == clock_name + "_gate" ? " (was ius-sim started with --gate?)" : ""));
    }
  }
}

SimGate::~SimGate() = default;

double SimGate::simTime() const {
  return static_cast<double>(clock_->nowNs() - kClockStartNs) * 1e-9;
}

double SimGate::gateTime() const {
  return static_cast<double>(gate_->nowNs() - kClockStartNs) * 1e-9;
}

double SimGate::doneTime() const {
  const std::int64_t done = done_->nowNs();
  return done < 0 ? -1.0 : static_cast<double>(done - kClockStartNs) * 1e-9;
}

std::int64_t SimGate::toNs(double t_s) const {
  if (!std::isfinite(t_s) || t_s < 0.0) {
    throw OrchestratorError("sim gate on clock '" + clock_name_ + "': time " + std::to_string(t_s) +
                            " s is not a finite time >= 0");
  }
  return kClockStartNs + std::llround(t_s * 1e9);
}

void SimGate::setHeartbeat(const std::string& socket_path, double every_s) {
  heartbeat_socket_ = socket_path;
  heartbeat_ns_ = every_s > 0.0 ? std::llround(every_s * 1e9) : 0;
}

void SimGate::runTo(double t_s) {
  const std::int64_t target = toNs(t_s);
  if (heartbeat_ns_ <= 0 || heartbeat_socket_.empty()) {
    runToNs(target);
    return;
  }
  // In pieces, a `status` (the supervisor's sign of life) while paused after each.
  for (std::int64_t next = std::min(target, clock_->nowNs() + heartbeat_ns_);;
       next = std::min(target, next + heartbeat_ns_)) {
    runToNs(next);
    sendCommandLine(heartbeat_socket_, "status", timeout_s_);
    if (next >= target) break;
  }
}

void SimGate::runFor(double dt_s) {
  runTo(simTime() + dt_s);
}

void SimGate::runToNs(std::int64_t target_ns) {
  if (gate_->nowNs() < target_ns) gate_->set(target_ns);
  const double deadline = wallNowS() + timeout_s_;
  // At the clock (done >= clock) the simulator is at a boundary whose cycle has run; it is
  // past the gate, so it holds there. The wait sleeps on the controller's done clock (a futex:
  // woken by its next cycle), so a step of one period costs microseconds, not a sleep quantum.
  while (true) {
    const std::uint32_t seen = done_->changes();
    const std::int64_t clock = clock_->nowNs();
    if (clock >= target_ns && done_->nowNs() >= clock) return;
    if (wallNowS() > deadline) {
      throw OrchestratorError("sim gate on clock '" + clock_name_ + "': simulated time " +
                              seconds(clock) + " (controller done at " + seconds(done_->nowNs()) +
                              ") did not reach " + seconds(target_ns) + " within " +
                              std::to_string(timeout_s_) +
                              " s of wall time: is ius-sim or ius-control stuck or gone?");
    }
    done_->waitForChange(seen, 1'000'000);
  }
}

std::string SimGate::command(const std::string& socket_path, const std::string& line,
                             double period_s) {
  const std::string verb = firstWord(line);
  if (verb == "status") return sendCommandLine(socket_path, line, timeout_s_);
  if (!(period_s > 0.0)) {
    throw OrchestratorError("sim gate command '" + line + "': period " + std::to_string(period_s) +
                            " s is not positive");
  }
  const std::int64_t period_ns = std::llround(period_s * 1e9);
  const bool is_stop = verb == "stop";
  const GateStatus before = GateStatus::parse(sendCommandLine(socket_path, "status", timeout_s_));
  PendingReply pending(socket_path, line);
  const double deadline = wallNowS() + timeout_s_;
  const auto timedOut = [&](const char* waiting_for) {
    return OrchestratorError("sim gate command '" + line + "' on '" + socket_path + "': no " +
                             waiting_for + " within " + std::to_string(timeout_s_) +
                             " s of wall time (simulated time " + seconds(clock_->nowNs()) + ")");
  };

  // Paused: until the server has handed it to the RT side (or answered it itself).
  while (true) {
    if (pending.ready(1)) return pending.reply();
    const GateStatus now = GateStatus::parse(sendCommandLine(socket_path, "status", timeout_s_));
    if (is_stop ? now.stops > before.stops : now.queued > before.queued) break;
    if (wallNowS() > deadline) throw timedOut("sign of the server queueing it");
  }
  // One period at a time, until the RT loop has answered it (a stop: its first cycle applies it).
  std::uint64_t results_seen = before.results;
  while (true) {
    runToNs(clock_->nowNs() + period_ns);
    bool answered = is_stop;
    if (!is_stop) {
      const GateStatus now = GateStatus::parse(sendCommandLine(socket_path, "status", timeout_s_));
      answered = now.results > results_seen;
      results_seen = now.results;
    }
    if (answered) {
      // The result exists at this cycle: its reply is on the way (another client's result
      // would not bring ours: then run on).
      const double reply_deadline = wallNowS() + std::min(timeout_s_, 2.0);
      while (wallNowS() < reply_deadline) {
        if (pending.ready(5)) return pending.reply();
      }
    } else if (pending.ready(0)) {
      return pending.reply();
    }
    if (wallNowS() > deadline) throw timedOut("reply");
  }
}

void SimGate::release() {
  gate_->set(std::numeric_limits<std::int64_t>::max());
}

}  // namespace ius::orchestrator
