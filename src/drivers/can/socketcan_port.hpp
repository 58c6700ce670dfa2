#pragma once
// SocketCAN backend: a raw CAN socket bound to one interface, non-blocking, with optional CAN FD,
// receive filters, error frames, SO_TIMESTAMP and the SO_RXQ_OVFL drop counter.
// Opening it where the kernel has no AF_CAN (these development machines) throws, naming the
// interface and EAFNOSUPPORT; the codecs it uses are in socketcan_codec.hpp and tested here.
// Bus-off recovery is not done on the RT thread: see BusOffSupervisor.
#include <linux/can.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/can_port.hpp"
#include "drivers/can/socketcan_codec.hpp"

namespace ius::can {

struct SocketCanOptions {
  bool fd = false;                  // CAN_RAW_FD_FRAMES
  std::vector<can_filter> filters;  // empty: receive everything
  can_err_mask_t error_mask = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_ACK | CAN_ERR_RESTARTED |
                              CAN_ERR_TX_TIMEOUT | CAN_ERR_PROT | CAN_ERR_BUSERROR;
  bool loopback = true;       // CAN_RAW_LOOPBACK: other sockets on this host see our frames
  bool receive_own = false;   // CAN_RAW_RECV_OWN_MSGS
  int send_buffer_bytes = 0;  // SO_SNDBUF when > 0
};

class SocketCanPort final : public Port {
 public:
  // Throws std::runtime_error naming the interface, the call and errno's text.
  SocketCanPort(const std::string& interface, const SocketCanOptions& options);
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  SendStatus send(const Frame& frame) override;
  bool receive(Frame& frame) override;
  PortStatistics statistics() const override { return counters_.snapshot(); }
  BusState state() const override { return state_.load(std::memory_order_acquire); }
  bool fdEnabled() const override { return options_.fd; }
  const char* name() const override { return interface_.c_str(); }
  const ErrorFrameInfo& lastError() const { return last_error_; }

 private:
  void onErrorFrame(const Frame& frame);

  std::string interface_;
  SocketCanOptions options_;
  int fd_ = -1;
  std::atomic<BusState> state_{BusState::kErrorActive};
  std::uint32_t last_drop_count_ = 0;
  bool have_drop_count_ = false;
  ErrorFrameInfo last_error_;
  alignas(8) std::array<std::uint8_t, 256> control_{};
  PortCounters counters_;
};

// Watches a port from a non-RT thread and, while it is bus-off, runs a restart action at most
// once per `retry_ms` (default action: `ip link set <ifname> type can restart`).
class BusOffSupervisor {
 public:
  using RestartAction = std::function<bool(const std::string& interface)>;
  BusOffSupervisor(const Port& port, std::string interface, int retry_ms = 100,
                   RestartAction action = {});
  ~BusOffSupervisor();
  BusOffSupervisor(const BusOffSupervisor&) = delete;
  BusOffSupervisor& operator=(const BusOffSupervisor&) = delete;
  std::uint64_t restarts() const { return restarts_.load(); }

  static bool restartWithIpLink(const std::string& interface);

 private:
  const Port& port_;
  std::string interface_;
  int retry_ms_;
  RestartAction action_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> restarts_{0};
  std::thread thread_;
};

}  // namespace ius::can
