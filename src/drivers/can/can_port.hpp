#pragma once
// A CAN port: non-blocking send and receive of frames, receive timestamps, statistics and the
// controller state. Backends: SocketCAN, the shared-memory virtual bus, a candump log player and
// wrappers (fault injector, recorder). Protocol code is written against this interface only.
#include <atomic>
#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace ius::can {

enum class SendStatus {
  kOk,
  kQueueFull,     // the transmit queue is full: the frame was not sent (counted)
  kBusOff,        // the controller is bus-off: nothing goes out until it recovers
  kInvalidFrame,  // length/flags not transmittable on this port (e.g. FD on a classical port)
  kError,         // any other OS error (counted)
};

enum class BusState { kErrorActive, kErrorWarning, kErrorPassive, kBusOff };

struct PortStatistics {
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_queue_full = 0;
  std::uint64_t tx_errors = 0;
  std::uint64_t rx_overflow = 0;  // frames lost before we read them (SO_RXQ_OVFL, ring lapped)
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off_events = 0;
};

// Counters written by the port's (RT) thread and read by any other thread.
class PortCounters {
 public:
  void add(std::atomic<std::uint64_t>& counter, std::uint64_t n = 1) {
    counter.store(counter.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }
  PortStatistics snapshot() const;

  std::atomic<std::uint64_t> tx_frames{0}, rx_frames{0}, tx_queue_full{0}, tx_errors{0},
      rx_overflow{0}, error_frames{0}, bus_off_events{0};
};

class Port {
 public:
  virtual ~Port() = default;
  // Queues one frame for transmission; never blocks.
  virtual SendStatus send(const Frame& frame) = 0;
  // Takes one received frame if there is one; never blocks. Error frames are delivered too
  // (Frame::isError()) when the backend produces them.
  virtual bool receive(Frame& frame) = 0;
  virtual PortStatistics statistics() const = 0;
  virtual BusState state() const { return BusState::kErrorActive; }
  virtual bool fdEnabled() const = 0;
  virtual const char* name() const = 0;
};

}  // namespace ius::can
