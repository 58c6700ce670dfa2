#pragma once
// The command API: a Unix stream socket speaking the line protocol of docs/command-protocol.md.
// One non-RT thread serves every client with non-blocking sockets and poll(); nothing a client
// does (not reading, flooding, idling) can block it.
//
// Replies mean what they say ("ok means applied"): a parsed command goes to the RT thread
// through the SPSC command queue (this thread is its only producer) and the client's reply waits
// until the RT loop pushes the CommandResult with the same sequence into the result ring; it is
// then describeCommandResult(result): "ok <command> <sequence>" or "error <command>: <reason>".
// No result within ServerOptions::ack_timeout_s -> "error ...: rt_loop = no answer" (the
// command may still be applied later: check status). A full queue is "error command queue
// full". Each client has at most one command outstanding; its later lines wait, in order, and
// are answered in order; other clients are never delayed by it. `status` is answered by this
// thread from the status callback, in the client's line order.
//
// `stop` never goes through the queue: the moment its line is read (even behind the same
// client's outstanding command) StopChannel::request() is called, and the reply "ok stop <n>"
// goes out once the RT loop reports StopChannel::applied >= n (same ack timeout).
//
// Limits: a client whose unsent replies exceed output_limit_bytes (it does not read) is dropped;
// one that sends nothing for idle_timeout_s with nothing outstanding is closed; at most
// max_clients are connected. When a new client arrives at the limit the longest-idle client
// (preferring one with no command outstanding) is told and closed: a new client, the operator's
// emergency tool above all, always gets in and can send `stop`. (A reserved slot would let in
// only one such client; eviction lets in every new one, and only costs clients that stay silent.)
//
// Access (socket_access.hpp, instance_lock.hpp): the socket gets ServerOptions::socket_mode and
// group after bind, before listen; each peer is checked with SO_PEERCRED and refused with one
// line "error access denied: ..."; "<socket>.lock" is flock'ed for the server's life so a second
// instance refuses to start; only a stale socket of ours is ever unlinked.
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "control/runtime/command.hpp"
#include "control/runtime/command_parser.hpp"
#include "control/runtime/command_result.hpp"
#include "control/runtime/spsc_ring.hpp"
#include "control/runtime/stop_channel.hpp"

namespace ius::runtime {

class InstanceLock;
class PeerPolicy;

struct ServerOptions {
  double ack_timeout_s = 0.5;    // a command or stop unanswered by the RT loop this long
  double idle_timeout_s = 60.0;  // a client silent this long is closed (<= 0: never)
  std::size_t output_limit_bytes = 64 * 1024;  // unsent replies above this: the client is dropped
  int max_clients = 16;                        // connected at once; the longest-idle one makes room
  mode_t socket_mode = 0660;                   // the socket file's mode, whatever the umask
  std::string group;  // the socket's group: name or gid; "" = the process's gid
};

struct ServerCounters {
  std::uint64_t accepted = 0;              // commands answered ok (status included)
  std::uint64_t rejected = 0;              // commands answered error
  std::uint64_t not_acknowledged = 0;      // of those: no RT answer within the ack timeout
  std::uint64_t clients_accepted = 0;      // connections admitted
  std::uint64_t denied = 0;                // connections refused by the peer check
  std::uint64_t dropped_slow_clients = 0;  // over output_limit_bytes
  std::uint64_t idle_closed = 0;           // closed after idle_timeout_s
  std::uint64_t evicted = 0;               // closed to make room at max_clients
};

class CommandServer {
 public:
  using StatusFunction = std::function<std::string()>;  // the text after "status "
  static constexpr std::size_t kMaxLineBytes = 512;
  static constexpr std::size_t kMaxWaitingLines = 64;  // per client; beyond, it is not read

  // "ok means applied": replies wait for `results` (RT -> server) and `stop_channel`.
  CommandServer(std::filesystem::path socket_path, CommandLimits limits, SpscRing<Command>& queue,
                SpscRing<CommandResult>& results, StopChannel& stop_channel, StatusFunction status,
                ServerOptions options = {});
  // Transitional (until the RT loop answers): "ok" as soon as the command is queued, and `stop`
  // goes through the queue like any command. Same limits and access rules.
  CommandServer(std::filesystem::path socket_path, CommandLimits limits, SpscRing<Command>& queue,
                StatusFunction status);
  ~CommandServer();
  CommandServer(const CommandServer&) = delete;
  CommandServer& operator=(const CommandServer&) = delete;

  // Takes the instance lock, checks/creates the directory, replaces only a stale socket of
  // ours, binds with the mode and group, starts the thread. Throws std::runtime_error naming the
  // path and the finding (see socket_access.hpp, instance_lock.hpp).
  void start();
  void stop();

  std::uint64_t accepted() const noexcept { return accepted_.load(); }
  std::uint64_t rejected() const noexcept { return rejected_.load(); }
  // Commands pushed into the RT queue so far (monotonic; `stop` and `status` are never queued):
  // a client that sees it go up knows its command is in the RT loop's queue.
  std::uint64_t queued() const noexcept { return queued_.load(std::memory_order_acquire); }
  ServerCounters counters() const noexcept;
  const ServerOptions& options() const noexcept { return options_; }

 private:
  struct Client;
  struct WaitingLine;
  using Clock = std::chrono::steady_clock;

  void serve();
  void acceptClients(std::vector<Client>& clients, Clock::time_point now);
  void readFrom(Client& client, Clock::time_point now);
  void takeLine(Client& client, const std::string& line);
  void advance(Client& client, Clock::time_point now);
  void collectResults(std::vector<Client>& clients);
  void collectStopsAndTimeouts(std::vector<Client>& clients, Clock::time_point now);
  void flush(Client& client);
  void closeClient(Client& client, const std::string& last_line);
  void closeIdle(std::vector<Client>& clients, Clock::time_point now);
  int pollTimeoutMs(const std::vector<Client>& clients, Clock::time_point now) const;

  std::filesystem::path socket_path_;
  CommandLimits limits_;
  SpscRing<Command>& queue_;
  SpscRing<CommandResult>* results_ = nullptr;  // null: transitional "ok when queued"
  StopChannel* stop_channel_ = nullptr;         // null: stop goes through the queue
  StatusFunction status_;
  ServerOptions options_;
  std::unique_ptr<InstanceLock> lock_;
  std::unique_ptr<PeerPolicy> policy_;
  dev_t socket_device_ = 0;  // the inode we bound: stop() unlinks only that one
  ino_t socket_inode_ = 0;
  int listen_fd_ = -1;
  int wake_fd_ = -1;  // eventfd: stop() wakes the poll
  std::thread thread_;
  std::uint64_t sequence_ = 0;  // server thread only
  std::uint64_t next_client_id_ = 0;
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> not_acknowledged_{0};
  std::atomic<std::uint64_t> clients_accepted_{0};
  std::atomic<std::uint64_t> denied_{0};
  std::atomic<std::uint64_t> dropped_slow_clients_{0};
  std::atomic<std::uint64_t> idle_closed_{0};
  std::atomic<std::uint64_t> evicted_{0};
  std::atomic<std::uint64_t> queued_{0};
};

// Client side (tools, tests): connects, sends `line`, returns the reply line. Throws
// std::runtime_error on connection failure or when no reply comes within timeout_s.
std::string sendCommand(const std::filesystem::path& socket_path, const std::string& line,
                        double timeout_s = 5.0);

}  // namespace ius::runtime
