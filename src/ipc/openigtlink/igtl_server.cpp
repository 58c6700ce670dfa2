#include "ipc/openigtlink/igtl_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "ipc/openigtlink/igtl_messages.hpp"

namespace ius::igtl {
namespace {

using SharedMessage = std::shared_ptr<const PackedMessage>;

std::string errnoText(int error) {
  return std::strerror(error);
}

struct Client {
  int fd = -1;
  std::deque<SharedMessage> queue;  // front is being written
  std::size_t front_offset = 0;     // bytes of the front already written
  std::size_t queued_bytes = 0;     // unwritten bytes in the queue
  bool dropped = false;             // overfull: the thread closes it
  bool closed = false;              // peer closed or a socket error: the thread closes it
};

}  // namespace

struct IgtlServer::Impl {
  IgtlServerOptions options;
  int listen_fd = -1;
  int wake_fd = -1;  // eventfd: new data queued, or stop
  int bound_port = 0;
  std::atomic<bool> stop{false};

  mutable std::mutex mutex;                      // guards clients' queues and flags, and counters
  std::vector<std::unique_ptr<Client>> clients;  // added and erased only by the thread
  Counters counters;

  std::thread thread;

  void wake() const {
    const std::uint64_t one = 1;
    // A full eventfd counter still wakes the poll; nothing to do on failure.
    [[maybe_unused]] const ssize_t written = ::write(wake_fd, &one, sizeof one);
  }

  void enqueue(PackedMessage&& bytes) {
    const auto message = std::make_shared<const PackedMessage>(std::move(bytes));
    {
      std::lock_guard lock(mutex);
      for (auto& client : clients) {
        if (client->dropped || client->closed) continue;
        if (client->queued_bytes + message->size() > options.max_queued_bytes_per_client) {
          client->dropped = true;
          client->queue.clear();
          client->queued_bytes = 0;
          ++counters.clients_dropped;
          continue;
        }
        client->queue.push_back(message);
        client->queued_bytes += message->size();
      }
    }
    wake();
  }

  void acceptPending() {
    while (true) {
      const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;  // EAGAIN: none left; other errors: retry on the next poll
      std::lock_guard lock(mutex);
      std::size_t connected = 0;
      for (const auto& client : clients) connected += !(client->dropped || client->closed);
      if (connected >= options.max_clients) {
        ::close(fd);  // refused: at capacity
        continue;
      }
      const int on = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);  // small TRANSFORMs go now
      auto client = std::make_unique<Client>();
      client->fd = fd;
      clients.push_back(std::move(client));
      ++counters.clients_accepted;
    }
  }

  // Reads and discards what the client sends (Slicer may send queries); false when the peer
  // closed or the socket failed.
  static bool drainIncoming(int fd) {
    std::uint8_t scratch[4096];
    while (true) {
      const ssize_t n = ::recv(fd, scratch, sizeof scratch, 0);
      if (n > 0) continue;
      if (n < 0 && errno == EINTR) continue;
      return n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK);
    }
  }

  // Writes the client's queue until it is empty or the socket is full. The front message is
  // written without the lock (send() never blocks here); a drop meanwhile clears the queue.
  void flush(Client& client) {
    while (true) {
      SharedMessage front;
      std::size_t offset = 0;
      {
        std::lock_guard lock(mutex);
        if (client.dropped || client.closed || client.queue.empty()) return;
        front = client.queue.front();
        offset = client.front_offset;
      }
      const ssize_t n =
          ::send(client.fd, front->data() + offset, front->size() - offset, MSG_NOSIGNAL);
      const int send_error = errno;
      std::lock_guard lock(mutex);
      if (n < 0) {
        if (send_error == EINTR) continue;
        if (send_error != EAGAIN && send_error != EWOULDBLOCK) client.closed = true;
        return;
      }
      if (client.dropped) return;
      const auto written = static_cast<std::size_t>(n);
      client.front_offset += written;
      client.queued_bytes -= written;
      counters.bytes_sent += written;
      if (client.front_offset == front->size()) {
        client.queue.pop_front();
        client.front_offset = 0;
        ++counters.messages_sent;
      }
    }
  }

  void closeFinished() {
    std::lock_guard lock(mutex);
    std::erase_if(clients, [](const std::unique_ptr<Client>& client) {
      if (!(client->dropped || client->closed)) return false;
      ::close(client->fd);
      return true;
    });
  }

  void run() {
    std::vector<pollfd> fds;
    std::vector<Client*> polled;  // polled[i] owns fds[i + 2]
    while (!stop.load()) {
      fds.assign({{wake_fd, POLLIN, 0}, {listen_fd, POLLIN, 0}});
      polled.clear();
      {
        std::lock_guard lock(mutex);
        for (auto& client : clients) {
          const short events = static_cast<short>(POLLIN | (client->queue.empty() ? 0 : POLLOUT));
          fds.push_back({client->fd, events, 0});
          polled.push_back(client.get());
        }
      }
      if (::poll(fds.data(), fds.size(), -1) < 0) {
        if (errno == EINTR) continue;
        return;  // unrecoverable (EFAULT, ENOMEM): the server goes quiet, the destructor cleans
      }
      if (fds[0].revents & POLLIN) {
        std::uint64_t count = 0;
        [[maybe_unused]] const ssize_t got = ::read(wake_fd, &count, sizeof count);
      }
      if (stop.load()) return;
      if (fds[1].revents & POLLIN) acceptPending();
      for (std::size_t i = 0; i < polled.size(); ++i) {
        Client& client = *polled[i];
        const short revents = fds[i + 2].revents;
        const bool open = !(revents & POLLIN) || drainIncoming(client.fd);
        if (!open || (revents & (POLLERR | POLLHUP | POLLNVAL))) {
          std::lock_guard lock(mutex);
          client.closed = true;
        }
        // Writable, or new data since the poll was set up: try now.
        flush(client);
      }
      closeFinished();
    }
  }
};

IgtlServer::IgtlServer(const IgtlServerOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  if (options.port < 0 || options.port > 65535) {
    throw std::invalid_argument("IgtlServerOptions.port = " + std::to_string(options.port) +
                                ": must be in [0, 65535]");
  }
  if (options.max_clients == 0) {
    throw std::invalid_argument("IgtlServerOptions.max_clients = 0: must be at least 1");
  }
  if (options.max_queued_bytes_per_client == 0) {
    throw std::invalid_argument(
        "IgtlServerOptions.max_queued_bytes_per_client = 0: must be at least 1");
  }
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(options.port));
  if (::inet_pton(AF_INET, options.bind_address.c_str(), &address.sin_addr) != 1) {
    throw std::invalid_argument("IgtlServerOptions.bind_address = '" + options.bind_address +
                                "': not an IPv4 address");
  }
  const std::string where =
      "OpenIGTLink server " + options.bind_address + ":" + std::to_string(options.port);
  auto fail = [&](const std::string& step, int error) {
    if (impl_->listen_fd >= 0) ::close(impl_->listen_fd);
    if (impl_->wake_fd >= 0) ::close(impl_->wake_fd);
    throw std::runtime_error(where + ": " + step + " failed: " + errnoText(error));
  };
  impl_->listen_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (impl_->listen_fd < 0) fail("socket", errno);
  // Restart without waiting out TIME_WAIT; a live listener on the port still makes bind fail.
  const int on = 1;
  ::setsockopt(impl_->listen_fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  if (::bind(impl_->listen_fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    fail("bind", errno);
  }
  if (::listen(impl_->listen_fd, 16) < 0) fail("listen", errno);
  sockaddr_in bound{};
  socklen_t bound_size = sizeof bound;
  if (::getsockname(impl_->listen_fd, reinterpret_cast<sockaddr*>(&bound), &bound_size) < 0) {
    fail("getsockname", errno);
  }
  impl_->bound_port = ntohs(bound.sin_port);
  impl_->wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (impl_->wake_fd < 0) fail("eventfd", errno);
  impl_->thread = std::thread([impl = impl_.get()] { impl->run(); });
}

IgtlServer::~IgtlServer() {
  impl_->stop.store(true);
  impl_->wake();
  impl_->thread.join();
  for (auto& client : impl_->clients) ::close(client->fd);
  ::close(impl_->listen_fd);
  ::close(impl_->wake_fd);
}

int IgtlServer::port() const {
  return impl_->bound_port;
}

std::size_t IgtlServer::clientCount() const {
  std::lock_guard lock(impl_->mutex);
  std::size_t connected = 0;
  for (const auto& client : impl_->clients) connected += !(client->dropped || client->closed);
  return connected;
}

void IgtlServer::sendTransform(const std::string& device_name,
                               const Eigen::Isometry3d& base_T_probe, double timestamp_s) {
  impl_->enqueue(packTransformMessage(device_name, base_T_probe, timestamp_s));
}

void IgtlServer::sendImage(const std::string& device_name, const cv::Mat& image_u8,
                           double pixel_spacing_x_m, double pixel_spacing_y_m,
                           const Eigen::Isometry3d& base_T_image, double timestamp_s) {
  impl_->enqueue(packImageMessage(device_name, image_u8, pixel_spacing_x_m, pixel_spacing_y_m,
                                  base_T_image, timestamp_s));
}

void IgtlServer::sendPolyData(const std::string& device_name,
                              const std::vector<Eigen::Vector3d>& vertices_m,
                              const std::vector<std::array<int, 3>>& triangles,
                              double timestamp_s) {
  impl_->enqueue(packPolyDataMessage(device_name, vertices_m, triangles, timestamp_s));
}

IgtlServer::Counters IgtlServer::counters() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->counters;
}

}  // namespace ius::igtl
