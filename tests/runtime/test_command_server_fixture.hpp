#pragma once
// Test helpers for the command server: a fake RT loop (a thread that, like the real one, takes a
// stop request first each cycle, then pops commands and pushes a CommandResult per command) and
// a raw non-blocking client that can pipeline lines, read replies one by one, or not read at all.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "control/runtime/command_result.hpp"
#include "control/runtime/command_server.hpp"
#include "control/runtime/spsc_ring.hpp"
#include "control/runtime/stop_channel.hpp"

namespace ius::runtime::testing {

// A fresh directory per test under /tmp (root-owned, sticky): mkdtemp gives mode 0700.
class TempDir {
 public:
  TempDir() {
    std::string pattern = "/tmp/ius-socket-test-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const char* name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

class FakeRtLoop {
 public:
  explicit FakeRtLoop(std::size_t queue_capacity = 64) : commands(queue_capacity), results(64) {}
  ~FakeRtLoop() { stopThread(); }

  SpscRing<Command> commands;
  SpscRing<CommandResult> results;
  StopChannel stop;
  std::atomic<bool> consume_commands{true};   // false: the command side is stuck
  std::atomic<bool> apply_stops{true};        // false: stops are never applied
  std::atomic<int> withhold_type{-1};         // commands of this CommandType get no result...
  std::atomic<bool> release_withheld{false};  // ...until this is set
  std::atomic<std::uint64_t> results_pushed{0};
  std::atomic<std::uint64_t> stops_popped_from_queue{0};
  // Set before start(): the refusal for a command (default: applied).
  std::function<CommandResult(const Command&)> judge;

  void start() {
    thread_ = std::thread([this] { run(); });
  }
  void stopThread() {
    running_.store(false);
    if (thread_.joinable()) thread_.join();
  }

 private:
  void run() {
    std::vector<CommandResult> withheld;
    while (running_.load()) {
      if (apply_stops.load()) {
        const std::uint64_t request = stop.newestRequest();  // latched the stop this cycle
        if (request != stop.applied.load()) stop.markApplied(request);
      }
      Command command;
      while (consume_commands.load() && commands.tryPop(command)) {
        if (command.type == CommandType::kStop) stops_popped_from_queue.fetch_add(1);
        CommandResult result;
        if (judge) result = judge(command);
        result.sequence = command.sequence;
        result.type = command.type;
        if (static_cast<int>(command.type) == withhold_type.load()) {
          withheld.push_back(result);
        } else {
          push(result);
        }
      }
      if (release_withheld.load()) {
        for (const CommandResult& result : withheld) push(result);
        withheld.clear();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  void push(const CommandResult& result) {
    results_pushed.fetch_add(1);  // before the push: a reply proves the result came first
    while (!results.tryPush(result)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

  std::atomic<bool> running_{true};
  std::thread thread_;
};

class RawClient {
 public:
  explicit RawClient(const std::filesystem::path& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
      const int error = errno;
      ::close(fd_);
      throw std::runtime_error("connect '" + path.string() + "': " + std::strerror(error));
    }
  }
  ~RawClient() { ::close(fd_); }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  int fd() const { return fd_; }

  // Sends everything (polling for room), false if the server closed.
  bool send(const std::string& text, double timeout_s = 5.0) {
    const auto deadline = deadlineIn(timeout_s);
    for (std::size_t sent = 0; sent < text.size();) {
      const ssize_t n =
          ::send(fd_, text.data() + sent, text.size() - sent, MSG_DONTWAIT | MSG_NOSIGNAL);
      if (n > 0) {
        sent += static_cast<std::size_t>(n);
      } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        pollFor(POLLOUT, 10);
      } else {
        return false;
      }
    }
    return true;
  }

  // The next reply line, or nullopt when none comes within timeout_s or the server closed.
  std::optional<std::string> readLine(double timeout_s) {
    const auto deadline = deadlineIn(timeout_s);
    for (;;) {
      if (const auto end = buffer_.find('\n'); end != std::string::npos) {
        std::string line = buffer_.substr(0, end);
        buffer_.erase(0, end + 1);
        return line;
      }
      if (closed_) return std::nullopt;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) return std::nullopt;
      pollFor(POLLIN, static_cast<int>(left));
      char chunk[4096];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, MSG_DONTWAIT);
      if (n > 0) buffer_.append(chunk, static_cast<std::size_t>(n));
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) closed_ = true;
    }
  }

  // True once the server has closed the connection (EOF) within timeout_s; lines before the
  // EOF are kept for readLine().
  bool closedByServer(double timeout_s) {
    const auto deadline = deadlineIn(timeout_s);
    while (!closed_ && std::chrono::steady_clock::now() < deadline) {
      pollFor(POLLIN, 10);
      char chunk[4096];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, MSG_DONTWAIT);
      if (n > 0) buffer_.append(chunk, static_cast<std::size_t>(n));
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) closed_ = true;
    }
    return closed_;
  }

 private:
  static std::chrono::steady_clock::time_point deadlineIn(double seconds) {
    return std::chrono::steady_clock::now() +
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(
               std::chrono::duration<double>(seconds));
  }
  void pollFor(short events, int timeout_ms) {
    pollfd entry{fd_, events, 0};
    ::poll(&entry, 1, timeout_ms);
  }

  int fd_ = -1;
  std::string buffer_;
  bool closed_ = false;
};

inline ServerOptions withAckTimeout(double seconds) {
  ServerOptions options;
  options.ack_timeout_s = seconds;
  return options;
}

// Polls `condition` every millisecond for up to timeout_s (a bound for a hang, not a measure).
inline bool eventually(const std::function<bool()>& condition, double timeout_s = 5.0) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace ius::runtime::testing
