#include "drivers/can/socketcan_port.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <spawn.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace ius::can {

namespace {
[[noreturn]] void fail(const std::string& interface, const char* call) {
  throw std::runtime_error(
      "SocketCAN '" + interface + "': " + call + " failed: " + std::strerror(errno) +
      (errno == EAFNOSUPPORT ? " (this kernel has no AF_CAN; use the virtual bus)" : ""));
}
}  // namespace

SocketCanPort::SocketCanPort(const std::string& interface, const SocketCanOptions& options)
    : interface_(interface), options_(options) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw std::runtime_error("SocketCAN interface name '" + interface + "' is empty or too long");
  }
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) fail(interface, "socket(PF_CAN, SOCK_RAW, CAN_RAW)");
  auto closeAndFail = [&](const char* call) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    errno = err;
    fail(interface, call);
  };
  const int on = 1;
  const int loopback = options.loopback ? 1 : 0;
  const int own = options.receive_own ? 1 : 0;
  if (options.fd && setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0)
    closeAndFail("setsockopt(CAN_RAW_FD_FRAMES)");
  if (!options.filters.empty() &&
      setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, options.filters.data(),
                 static_cast<socklen_t>(options.filters.size() * sizeof(can_filter))) != 0)
    closeAndFail("setsockopt(CAN_RAW_FILTER)");
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &options.error_mask,
                 sizeof options.error_mask) != 0)
    closeAndFail("setsockopt(CAN_RAW_ERR_FILTER)");
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, sizeof loopback) != 0)
    closeAndFail("setsockopt(CAN_RAW_LOOPBACK)");
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) != 0)
    closeAndFail("setsockopt(CAN_RAW_RECV_OWN_MSGS)");
  if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0)
    closeAndFail("setsockopt(SO_TIMESTAMP)");
  if (setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0)
    closeAndFail("setsockopt(SO_RXQ_OVFL)");
  if (options.send_buffer_bytes > 0 &&
      setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &options.send_buffer_bytes,
                 sizeof options.send_buffer_bytes) != 0)
    closeAndFail("setsockopt(SO_SNDBUF)");
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) closeAndFail("ioctl(SIOCGIFINDEX)");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) closeAndFail("bind");
}

SocketCanPort::~SocketCanPort() {
  if (fd_ >= 0) ::close(fd_);
}

SendStatus SocketCanPort::send(const Frame& frame) {
  if (!isTransmittable(frame) || (frame.fd && !options_.fd)) return SendStatus::kInvalidFrame;
  if (state_.load(std::memory_order_acquire) == BusState::kBusOff) return SendStatus::kBusOff;
  alignas(8) std::uint8_t buffer[CANFD_MTU];
  const std::size_t size = encodeSocketCanWrite(frame, buffer);
  const ssize_t n = ::write(fd_, buffer, size);
  if (n == static_cast<ssize_t>(size)) {
    counters_.add(counters_.tx_frames);
    return SendStatus::kOk;
  }
  if (n < 0 && (errno == EAGAIN || errno == ENOBUFS)) {
    counters_.add(counters_.tx_queue_full);
    return SendStatus::kQueueFull;
  }
  counters_.add(counters_.tx_errors);
  return SendStatus::kError;
}

bool SocketCanPort::receive(Frame& frame) {
  alignas(8) std::uint8_t buffer[CANFD_MTU];
  iovec iov{buffer, sizeof buffer};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control_.data();
  msg.msg_controllen = control_.size();
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n <= 0) return false;
  auto decoded = decodeSocketCanRead(buffer, static_cast<std::size_t>(n));
  if (!decoded) return false;
  frame = *decoded;
  const ReceiveMeta meta = parseReceiveControl(msg);
  if (meta.has_timestamp) frame.timestamp_ns = meta.timestamp_ns;
  if (meta.has_drop_count) {
    // The kernel counter is cumulative; count only what is new since the last frame.
    if (have_drop_count_)
      counters_.add(counters_.rx_overflow, meta.drop_count - last_drop_count_);
    else
      counters_.add(counters_.rx_overflow, meta.drop_count);
    last_drop_count_ = meta.drop_count;
    have_drop_count_ = true;
  }
  if (frame.isError()) {
    onErrorFrame(frame);
  } else {
    counters_.add(counters_.rx_frames);
  }
  return true;
}

void SocketCanPort::onErrorFrame(const Frame& frame) {
  counters_.add(counters_.error_frames);
  last_error_ = decodeErrorFrame(frame);
  if (last_error_.bus_off) {
    if (state_.load() != BusState::kBusOff) counters_.add(counters_.bus_off_events);
    state_.store(BusState::kBusOff, std::memory_order_release);
  } else if (last_error_.restarted || (last_error_.controller & CAN_ERR_CRTL_ACTIVE)) {
    state_.store(BusState::kErrorActive, std::memory_order_release);
  } else if (last_error_.error_passive) {
    state_.store(BusState::kErrorPassive, std::memory_order_release);
  } else if (last_error_.error_warning) {
    state_.store(BusState::kErrorWarning, std::memory_order_release);
  }
}

BusOffSupervisor::BusOffSupervisor(const Port& port, std::string interface, int retry_ms,
                                   RestartAction action)
    : port_(port),
      interface_(std::move(interface)),
      retry_ms_(retry_ms),
      action_(action ? std::move(action) : RestartAction(&BusOffSupervisor::restartWithIpLink)) {
  thread_ = std::thread([this] {
    while (!stop_.load()) {
      if (port_.state() == BusState::kBusOff && action_(interface_)) restarts_.fetch_add(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(retry_ms_));
    }
  });
}

BusOffSupervisor::~BusOffSupervisor() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

bool BusOffSupervisor::restartWithIpLink(const std::string& interface) {
  std::string dev = interface;
  char arg0[] = "ip", arg1[] = "link", arg2[] = "set", arg4[] = "type", arg5[] = "can",
       arg6[] = "restart";
  char* argv[] = {arg0, arg1, arg2, dev.data(), arg4, arg5, arg6, nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "ip", nullptr, nullptr, argv, environ) != 0) return false;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace ius::can
