#include "orchestrator/command_client.hpp"

#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "orchestrator/orchestrator_error.hpp"

namespace ius::orchestrator {

namespace {

// Closes the socket on every path out.
struct Socket {
  int fd;
  ~Socket() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void fail(const std::string& socket_path, const std::string& what, int error) {
  throw OrchestratorError("command socket '" + socket_path + "': " + what + ": " +
                          std::strerror(error));
}

}  // namespace

std::string sendCommandLine(const std::string& socket_path, const std::string& line,
                            double timeout_s) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (socket_path.size() >= sizeof(address.sun_path)) {
    throw OrchestratorError("command socket '" + socket_path + "': path longer than " +
                            std::to_string(sizeof(address.sun_path) - 1) + " characters");
  }
  std::memcpy(address.sun_path, socket_path.c_str(), socket_path.size() + 1);

  const Socket socket{::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0)};
  if (socket.fd < 0) fail(socket_path, "socket", errno);
  timeval timeout{};
  timeout.tv_sec = static_cast<time_t>(timeout_s);
  timeout.tv_usec = static_cast<suseconds_t>((timeout_s - std::floor(timeout_s)) * 1e6);
  ::setsockopt(socket.fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  ::setsockopt(socket.fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof(timeout));
  if (::connect(socket.fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    fail(socket_path, "connect", errno);
  }
  const std::string text = line + "\n";
  for (std::size_t sent = 0; sent < text.size();) {
    const ssize_t n = ::send(socket.fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(socket_path, "sending '" + line + "'", errno);
    sent += static_cast<std::size_t>(n);
  }
  std::string reply;
  char buffer[256];
  while (reply.find('\n') == std::string::npos) {
    const ssize_t n = ::recv(socket.fd, buffer, sizeof(buffer), 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      fail(socket_path, "reply to '" + line + "'",
           errno == EAGAIN || errno == EWOULDBLOCK ? ETIMEDOUT : errno);
    }
    if (n == 0) break;  // the server closed after its reply
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  if (const auto end = reply.find('\n'); end != std::string::npos) reply.resize(end);
  return reply;
}

}  // namespace ius::orchestrator
