#include "control/runtime/command_server.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <stdexcept>

#include "control/runtime/instance_lock.hpp"
#include "control/runtime/socket_access.hpp"

namespace ius::runtime {
namespace {

sockaddr_un socketAddress(const std::filesystem::path& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string text = path.string();
  if (text.size() >= sizeof(address.sun_path)) {
    throw std::runtime_error("command socket path '" + text + "' is longer than " +
                             std::to_string(sizeof(address.sun_path) - 1) + " characters");
  }
  std::memcpy(address.sun_path, text.c_str(), text.size() + 1);
  return address;
}

// Best effort, never blocks: for the one line before a close (denied, evicted, idle).
void sendLastLine(int fd, const std::string& line) {
  if (line.empty()) return;
  const std::string text = line + "\n";
  [[maybe_unused]] const ssize_t n =
      ::send(fd, text.data(), text.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
}

std::string seconds(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

struct CommandServer::WaitingLine {
  enum class Kind : std::uint8_t { kReply, kStatus, kCommand, kStop };
  Kind kind = Kind::kReply;
  std::string reply;              // kReply: the whole reply (an error found while parsing)
  Command command;                // kCommand
  std::uint64_t stop_number = 0;  // kStop: the StopChannel request already made
};

struct CommandServer::Client {
  enum class Awaiting : std::uint8_t { kNothing, kResult, kStop };

  int fd = -1;
  std::uint64_t id = 0;
  std::string input;  // bytes after the last newline
  bool overlong = false;
  bool input_closed = false;      // the peer shut down its sending side
  std::deque<WaitingLine> lines;  // complete lines not yet answered, in order
  std::string output;             // replies the kernel has not taken yet
  Awaiting awaiting = Awaiting::kNothing;
  std::uint64_t awaited_number = 0;  // the command's sequence, or the stop request
  CommandType awaited_type = CommandType::kHold;
  Clock::time_point deadline{};
  Clock::time_point last_input{};

  bool open() const noexcept { return fd >= 0; }
  bool busy() const noexcept { return awaiting != Awaiting::kNothing || !lines.empty(); }
};

CommandServer::CommandServer(std::filesystem::path socket_path, CommandLimits limits,
                             SpscRing<Command>& queue, SpscRing<CommandResult>& results,
                             StopChannel& stop_channel, StatusFunction status,
                             ServerOptions options)
    : socket_path_(std::move(socket_path)),
      limits_(limits),
      queue_(queue),
      results_(&results),
      stop_channel_(&stop_channel),
      status_(std::move(status)),
      options_(std::move(options)) {}

CommandServer::CommandServer(std::filesystem::path socket_path, CommandLimits limits,
                             SpscRing<Command>& queue, StatusFunction status)
    : socket_path_(std::move(socket_path)),
      limits_(limits),
      queue_(queue),
      status_(std::move(status)) {}

CommandServer::~CommandServer() {
  stop();
}

ServerCounters CommandServer::counters() const noexcept {
  ServerCounters c;
  c.accepted = accepted_.load();
  c.rejected = rejected_.load();
  c.not_acknowledged = not_acknowledged_.load();
  c.clients_accepted = clients_accepted_.load();
  c.denied = denied_.load();
  c.dropped_slow_clients = dropped_slow_clients_.load();
  c.idle_closed = idle_closed_.load();
  c.evicted = evicted_.load();
  return c;
}

void CommandServer::start() {
  if (options_.max_clients < 1) {
    throw std::runtime_error(
        "command server max_clients = " + std::to_string(options_.max_clients) + " must be >= 1");
  }
  if (!(options_.ack_timeout_s > 0.0)) {
    throw std::runtime_error("command server ack_timeout_s = " + seconds(options_.ack_timeout_s) +
                             " must be > 0 s");
  }
  const sockaddr_un address = socketAddress(socket_path_);
  const gid_t group = resolveSocketGroup(options_.group);
  prepareSocketDirectory(socket_path_.parent_path(), group);
  auto lock = std::make_unique<InstanceLock>(socket_path_);
  removeStaleSocket(socket_path_);

  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket(AF_UNIX): ") + std::strerror(errno));
  const auto fail = [&](const std::string& what, bool bound) {
    const int error = errno;
    ::close(fd);
    if (bound) ::unlink(socket_path_.c_str());
    throw std::runtime_error("command socket '" + socket_path_.string() + "': " + what + ": " +
                             std::strerror(error));
  };
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    fail("bind failed", false);
  }
  // Nobody can connect before listen(): set the mode and group now, whatever the umask gave.
  struct stat info {};
  if (::lstat(socket_path_.c_str(), &info) != 0) fail("stat after bind failed", true);
  if (::chmod(socket_path_.c_str(), options_.socket_mode) != 0) {
    char mode[16];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(options_.socket_mode));
    fail(std::string("chmod ") + mode + " failed", true);
  }
  if (::chown(socket_path_.c_str(), static_cast<uid_t>(-1), group) != 0) {
    fail("chown to group " + describeGroup(group) + " failed", true);
  }
  if (::listen(fd, 64) != 0) fail("listen failed", true);
  const int wake = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake < 0) fail("eventfd failed", true);

  socket_device_ = info.st_dev;
  socket_inode_ = info.st_ino;
  policy_ = std::make_unique<PeerPolicy>(::geteuid(), group);
  lock_ = std::move(lock);
  listen_fd_ = fd;
  wake_fd_ = wake;
  thread_ = std::thread([this] { serve(); });
}

void CommandServer::stop() {
  if (thread_.joinable()) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof(one));
    thread_.join();
  }
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    listen_fd_ = -1;
    // Only the socket we bound: never a file someone put there since.
    struct stat info {};
    if (::lstat(socket_path_.c_str(), &info) == 0 && info.st_dev == socket_device_ &&
        info.st_ino == socket_inode_) {
      ::unlink(socket_path_.c_str());
    }
  }
  if (wake_fd_ >= 0) {
    ::close(wake_fd_);
    wake_fd_ = -1;
  }
  lock_.reset();
}

void CommandServer::acceptClients(std::vector<Client>& clients, Clock::time_point now) {
  for (int round = 0; round < 64; ++round) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN: none left; anything else: retried on the next poll
    const std::optional<PeerCredentials> peer = readPeerCredentials(fd);
    const std::string denial = peer ? policy_->denial(*peer) : policy_->denialWithoutCredentials();
    if (!denial.empty()) {
      denied_.fetch_add(1);
      std::fprintf(stderr, "ius-control: command socket: %s (pid %d)\n", denial.c_str() + 6,
                   peer ? static_cast<int>(peer->pid) : -1);
      sendLastLine(fd, denial);
      ::close(fd);
      continue;
    }
    const auto open_count =
        std::count_if(clients.begin(), clients.end(), [](const Client& c) { return c.open(); });
    if (open_count >= options_.max_clients) {
      // The longest-idle client makes room; one with a command outstanding only if all have.
      Client* victim = nullptr;
      for (Client& c : clients) {
        if (!c.open()) continue;
        const bool better = victim == nullptr || (victim->busy() && !c.busy()) ||
                            (victim->busy() == c.busy() && c.last_input < victim->last_input);
        if (better) victim = &c;
      }
      const double idle_s = std::chrono::duration<double>(now - victim->last_input).count();
      evicted_.fetch_add(1);
      closeClient(*victim, "error closed: " + std::to_string(options_.max_clients) +
                               " clients connected and this one was idle longest (" +
                               seconds(idle_s) + " s)");
    }
    Client client;
    client.fd = fd;
    client.id = ++next_client_id_;
    client.last_input = now;
    clients.push_back(std::move(client));
    clients_accepted_.fetch_add(1);
  }
}

void CommandServer::readFrom(Client& client, Clock::time_point now) {
  char buffer[4096];
  const ssize_t n = ::recv(client.fd, buffer, sizeof buffer, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
    closeClient(client, "");
    return;
  }
  if (n == 0) {
    client.input_closed = true;  // it may still wait for its replies
    return;
  }
  client.last_input = now;
  for (ssize_t k = 0; k < n; ++k) {
    if (buffer[k] == '\n') {
      takeLine(client, client.input);
      client.input.clear();
      client.overlong = false;
    } else if (client.input.size() < kMaxLineBytes) {
      client.input.push_back(buffer[k]);
    } else {
      client.overlong = true;
    }
  }
}

void CommandServer::takeLine(Client& client, const std::string& line) {
  WaitingLine waiting;
  if (client.overlong) {
    waiting.reply = "error line longer than " + std::to_string(kMaxLineBytes) + " bytes";
    rejected_.fetch_add(1);
  } else if (const CommandParse parse = parseCommand(line, limits_); !parse.command) {
    waiting.reply = "error " + parse.error;
    rejected_.fetch_add(1);
  } else if (parse.command->type == CommandType::kStatus) {
    waiting.kind = WaitingLine::Kind::kStatus;
  } else if (parse.command->type == CommandType::kStop && stop_channel_ != nullptr) {
    // Requested now, ahead of anything this client still has waiting: a stop is never queued.
    waiting.kind = WaitingLine::Kind::kStop;
    waiting.stop_number = stop_channel_->request();
  } else {
    waiting.kind = WaitingLine::Kind::kCommand;
    waiting.command = *parse.command;
  }
  client.lines.push_back(std::move(waiting));
}

void CommandServer::advance(Client& client, Clock::time_point now) {
  const auto deadline = now + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(options_.ack_timeout_s));
  while (client.open() && client.awaiting == Client::Awaiting::kNothing && !client.lines.empty() &&
         client.output.size() <= options_.output_limit_bytes) {
    WaitingLine line = std::move(client.lines.front());
    client.lines.pop_front();
    switch (line.kind) {
      case WaitingLine::Kind::kReply:
        client.output += line.reply + "\n";
        break;
      case WaitingLine::Kind::kStatus:
        accepted_.fetch_add(1);
        client.output += "status " + (status_ ? status_() : std::string("unavailable")) + "\n";
        break;
      case WaitingLine::Kind::kStop:
        client.awaiting = Client::Awaiting::kStop;
        client.awaited_number = line.stop_number;
        client.awaited_type = CommandType::kStop;
        client.deadline = deadline;
        break;
      case WaitingLine::Kind::kCommand: {
        Command command = line.command;
        command.sequence = ++sequence_;
        if (!queue_.tryPush(command)) {
          rejected_.fetch_add(1);
          client.output += "error command queue full (" + std::to_string(queue_.capacity()) +
                           " pending): the RT loop is not consuming commands\n";
        } else if (queued_.fetch_add(1, std::memory_order_release); results_ == nullptr) {
          // transitional: ok when queued
          accepted_.fetch_add(1);
          client.output += "ok " + std::string(toString(command.type)) + " " +
                           std::to_string(command.sequence) + "\n";
        } else {
          client.awaiting = Client::Awaiting::kResult;
          client.awaited_number = command.sequence;
          client.awaited_type = command.type;
          client.deadline = deadline;
        }
        break;
      }
    }
  }
}

void CommandServer::collectResults(std::vector<Client>& clients) {
  if (results_ == nullptr) return;
  CommandResult result;
  while (results_->tryPop(result)) {
    for (Client& client : clients) {
      if (client.open() && client.awaiting == Client::Awaiting::kResult &&
          client.awaited_number == result.sequence) {
        (result.refusal == Refusal::kNone ? accepted_ : rejected_).fetch_add(1);
        client.output += describeCommandResult(result) + "\n";
        client.awaiting = Client::Awaiting::kNothing;
        break;
      }
    }
    // No client waits for it: it timed out or its client left. The RT loop has logged it.
  }
}

void CommandServer::collectStopsAndTimeouts(std::vector<Client>& clients, Clock::time_point now) {
  const std::uint64_t applied =
      stop_channel_ != nullptr ? stop_channel_->applied.load(std::memory_order_acquire) : 0;
  for (Client& client : clients) {
    if (!client.open() || client.awaiting == Client::Awaiting::kNothing) continue;
    CommandResult result;
    result.sequence = client.awaited_number;
    result.type = client.awaited_type;
    if (client.awaiting == Client::Awaiting::kStop && applied >= client.awaited_number) {
      accepted_.fetch_add(1);
    } else if (now >= client.deadline) {
      result.refusal = Refusal::kNotAcknowledged;
      result.value = options_.ack_timeout_s;
      rejected_.fetch_add(1);
      not_acknowledged_.fetch_add(1);
    } else {
      continue;
    }
    client.output += describeCommandResult(result) + "\n";
    client.awaiting = Client::Awaiting::kNothing;
  }
}

void CommandServer::flush(Client& client) {
  while (client.open() && !client.output.empty()) {
    const ssize_t n =
        ::send(client.fd, client.output.data(), client.output.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n > 0) {
      client.output.erase(0, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    closeClient(client, "");  // EPIPE and friends: it went away
    return;
  }
  if (client.open() && client.output.size() > options_.output_limit_bytes) {
    dropped_slow_clients_.fetch_add(1);
    std::fprintf(stderr,
                 "ius-control: command socket: dropped a client that does not read its replies "
                 "(%zu bytes unsent, limit %zu)\n",
                 client.output.size(), options_.output_limit_bytes);
    closeClient(client, "");
  }
}

void CommandServer::closeClient(Client& client, const std::string& last_line) {
  if (!client.open()) return;
  sendLastLine(client.fd, last_line);
  ::close(client.fd);
  client.fd = -1;
}

void CommandServer::closeIdle(std::vector<Client>& clients, Clock::time_point now) {
  for (Client& client : clients) {
    if (!client.open()) continue;
    if (client.input_closed && !client.busy() && client.output.empty()) {
      closeClient(client, "");  // it said all it had to say and has all its replies
      continue;
    }
    if (options_.idle_timeout_s <= 0.0 || client.busy()) continue;
    if (std::chrono::duration<double>(now - client.last_input).count() >= options_.idle_timeout_s) {
      idle_closed_.fetch_add(1);
      closeClient(client, "error closed: idle for " + seconds(options_.idle_timeout_s) + " s");
    }
  }
}

int CommandServer::pollTimeoutMs(const std::vector<Client>& clients, Clock::time_point now) const {
  // The RT side answers through rings, not fds: look every millisecond while anyone waits.
  double wait_s = 1.0;
  for (const Client& client : clients) {
    if (!client.open()) continue;
    if (client.awaiting != Client::Awaiting::kNothing) return 1;
    if (options_.idle_timeout_s > 0.0 && !client.busy()) {
      const double left =
          options_.idle_timeout_s - std::chrono::duration<double>(now - client.last_input).count();
      wait_s = std::min(wait_s, std::max(left, 0.0));
    }
  }
  return static_cast<int>(std::ceil(wait_s * 1000.0));
}

void CommandServer::serve() {
  std::vector<Client> clients;
  std::vector<pollfd> fds;
  std::vector<std::size_t> polled;  // fds[2 + k] is clients[polled[k]]
  for (;;) {
    fds.clear();
    polled.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    fds.push_back({listen_fd_, POLLIN, 0});
    for (std::size_t i = 0; i < clients.size(); ++i) {
      const Client& client = clients[i];
      short events = 0;
      if (!client.input_closed && client.lines.size() < kMaxWaitingLines) events |= POLLIN;
      if (!client.output.empty()) events |= POLLOUT;
      if (events == 0) continue;  // nothing to read or write: POLLHUP would only spin
      fds.push_back({client.fd, events, 0});
      polled.push_back(i);
    }
    if (::poll(fds.data(), fds.size(), pollTimeoutMs(clients, Clock::now())) < 0 &&
        errno != EINTR) {
      break;
    }
    if (fds[0].revents != 0) break;
    const Clock::time_point now = Clock::now();
    // Clients first (accepting may evict one of them), then new ones.
    for (std::size_t k = 0; k < polled.size(); ++k) {
      Client& client = clients[polled[k]];
      const short revents = fds[k + 2].revents;
      if ((revents & (POLLIN | POLLHUP | POLLERR)) != 0 && (fds[k + 2].events & POLLIN) != 0) {
        readFrom(client, now);
      }
      if ((revents & (POLLOUT | POLLHUP | POLLERR)) != 0) flush(client);
    }
    if ((fds[1].revents & POLLIN) != 0) acceptClients(clients, now);
    collectResults(clients);
    collectStopsAndTimeouts(clients, now);
    for (Client& client : clients) {
      advance(client, now);
      flush(client);
    }
    closeIdle(clients, now);
    std::erase_if(clients, [](const Client& c) { return !c.open(); });
  }
  for (Client& client : clients) closeClient(client, "");
}

std::string sendCommand(const std::filesystem::path& socket_path, const std::string& line,
                        double timeout_s) {
  const sockaddr_un address = socketAddress(socket_path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket(AF_UNIX): ") + std::strerror(errno));
  timeval timeout{};
  timeout.tv_sec = static_cast<time_t>(timeout_s);
  timeout.tv_usec = static_cast<suseconds_t>((timeout_s - std::floor(timeout_s)) * 1e6);
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof(timeout));
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    const int error = errno;
    ::close(fd);
    throw std::runtime_error("cannot connect to '" + socket_path.string() +
                             "': " + std::strerror(error));
  }
  const std::string text = line + "\n";
  for (std::size_t sent = 0; sent < text.size();) {
    const ssize_t n = ::send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the server closed: its reply (if any) is still read below
    sent += static_cast<std::size_t>(n);
  }
  std::string reply;
  char buffer[256];
  while (reply.find('\n') == std::string::npos) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw std::runtime_error("no reply to '" + line + "' from '" + socket_path.string() + "': " +
                               (error == EAGAIN || error == EWOULDBLOCK
                                    ? "timed out after " + seconds(timeout_s) + " s"
                                    : std::strerror(error)));
    }
    if (n == 0) break;
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (const auto end = reply.find('\n'); end != std::string::npos) reply.resize(end);
  return reply;
}

}  // namespace ius::runtime
