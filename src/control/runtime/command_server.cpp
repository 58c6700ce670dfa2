#include "control/runtime/command_server.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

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

void writeAll(int fd, const std::string& text) {
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = ::send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the client went away; its reply is lost, nothing else is
    sent += static_cast<std::size_t>(n);
  }
}

struct Client {
  int fd = -1;
  std::string pending;  // bytes after the last newline
  bool overlong = false;
};

}  // namespace

CommandServer::CommandServer(std::filesystem::path socket_path, CommandLimits limits,
                             SpscRing<Command>& queue, StatusFunction status)
    : socket_path_(std::move(socket_path)),
      limits_(limits),
      queue_(queue),
      status_(std::move(status)) {}

CommandServer::~CommandServer() {
  stop();
}

std::string CommandServer::handleLine(std::string_view line) {
  const CommandParse parse = parseCommand(line, limits_);
  if (!parse.command) {
    rejected_.fetch_add(1);
    return "error " + parse.error;
  }
  Command command = *parse.command;
  if (command.type == CommandType::kStatus) {
    accepted_.fetch_add(1);
    return "status " + (status_ ? status_() : std::string("unavailable"));
  }
  command.sequence = sequence_.fetch_add(1) + 1;
  if (!queue_.tryPush(command)) {
    rejected_.fetch_add(1);
    return "error command queue full (" + std::to_string(queue_.capacity()) +
           " pending): the RT loop is not consuming commands";
  }
  accepted_.fetch_add(1);
  return "ok " + std::string(toString(command.type)) + " " + std::to_string(command.sequence);
}

void CommandServer::start() {
  const sockaddr_un address = socketAddress(socket_path_);
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0)
    throw std::runtime_error(std::string("socket(AF_UNIX): ") + std::strerror(errno));
  ::unlink(socket_path_.c_str());  // a stale socket of a crashed run
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 ||
      ::listen(listen_fd_, kMaxClients) != 0) {
    const int error = errno;
    ::close(listen_fd_);
    listen_fd_ = -1;
    throw std::runtime_error("command socket '" + socket_path_.string() +
                             "': bind/listen failed: " + std::strerror(error));
  }
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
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
    ::unlink(socket_path_.c_str());
    listen_fd_ = -1;
  }
  if (wake_fd_ >= 0) {
    ::close(wake_fd_);
    wake_fd_ = -1;
  }
}

void CommandServer::serve() {
  std::vector<Client> clients;
  for (;;) {
    std::vector<pollfd> fds;
    fds.push_back({wake_fd_, POLLIN, 0});
    fds.push_back({listen_fd_, POLLIN, 0});
    for (const auto& client : clients) fds.push_back({client.fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (fds[0].revents) break;
    if (fds[1].revents & POLLIN) {
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd >= 0) {
        if (static_cast<int>(clients.size()) >= kMaxClients) {
          writeAll(fd, "error too many clients (" + std::to_string(kMaxClients) + ")\n");
          ::close(fd);
        } else {
          clients.push_back({fd, {}, false});
        }
      }
    }
    // Only the clients that were polled: one accepted just now has no entry in fds yet.
    const std::size_t polled_clients = fds.size() - 2;
    for (std::size_t i = 0; i < polled_clients; ++i) {
      if (!(fds[i + 2].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Client& client = clients[i];
      char buffer[1024];
      const ssize_t n = ::recv(client.fd, buffer, sizeof(buffer), 0);
      if (n <= 0) {
        ::close(client.fd);
        client.fd = -1;
        continue;
      }
      for (ssize_t k = 0; k < n; ++k) {
        if (buffer[k] == '\n') {
          const std::string reply =
              client.overlong ? "error line longer than " + std::to_string(kMaxLineBytes) + " bytes"
                              : handleLine(client.pending);
          if (client.overlong) rejected_.fetch_add(1);
          writeAll(client.fd, reply + "\n");
          client.pending.clear();
          client.overlong = false;
        } else if (client.pending.size() < kMaxLineBytes) {
          client.pending.push_back(buffer[k]);
        } else {
          client.overlong = true;
        }
      }
    }
    std::erase_if(clients, [](const Client& c) { return c.fd < 0; });
  }
  for (const auto& client : clients) ::close(client.fd);
}

std::string sendCommand(const std::filesystem::path& socket_path, const std::string& line) {
  const sockaddr_un address = socketAddress(socket_path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket(AF_UNIX): ") + std::strerror(errno));
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    const int error = errno;
    ::close(fd);
    throw std::runtime_error("cannot connect to '" + socket_path.string() +
                             "': " + std::strerror(error));
  }
  writeAll(fd, line + "\n");
  std::string reply;
  char c;
  while (::recv(fd, &c, 1, 0) == 1 && c != '\n') reply.push_back(c);
  ::close(fd);
  return reply;
}

}  // namespace ius::runtime
