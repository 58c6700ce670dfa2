#pragma once
// The command API: a Unix stream socket speaking the line protocol of docs/command-protocol.md.
// A non-RT thread accepts clients, parses each line with parseCommand() and either queues the
// Command for the RT thread (SPSC ring: this thread is its only producer) and answers
// "ok <command> <sequence>", or answers "error <reason>". "status" is answered here, from a
// callback, without touching the RT side.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "control/runtime/command.hpp"
#include "control/runtime/command_parser.hpp"
#include "control/runtime/spsc_ring.hpp"

namespace ius::runtime {

class CommandServer {
 public:
  using StatusFunction = std::function<std::string()>;  // the text after "status "
  static constexpr std::size_t kMaxLineBytes = 512;
  static constexpr int kMaxClients = 8;

  CommandServer(std::filesystem::path socket_path, CommandLimits limits, SpscRing<Command>& queue,
                StatusFunction status);
  ~CommandServer();
  CommandServer(const CommandServer&) = delete;
  CommandServer& operator=(const CommandServer&) = delete;

  // Binds the socket (replacing a stale one) and starts the thread. Throws std::runtime_error
  // naming the path and errno's text.
  void start();
  void stop();

  // One line in, one reply out (without the newline). Used by the thread; public for tests.
  std::string handleLine(std::string_view line);

  std::uint64_t accepted() const noexcept { return accepted_.load(); }
  std::uint64_t rejected() const noexcept { return rejected_.load(); }

 private:
  void serve();

  std::filesystem::path socket_path_;
  CommandLimits limits_;
  SpscRing<Command>& queue_;
  StatusFunction status_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;  // eventfd: stop() wakes the poll
  std::thread thread_;
  std::atomic<std::uint64_t> sequence_{0};
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> rejected_{0};
};

// Client side (tools, tests): connects, sends `line`, returns the reply line. Throws
// std::runtime_error on connection failure.
std::string sendCommand(const std::filesystem::path& socket_path, const std::string& line);

}  // namespace ius::runtime
