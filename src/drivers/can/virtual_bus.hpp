#pragma once
// A CAN bus in POSIX shared memory, for machines without kernel CAN. Any number of processes
// (up to kMaxNodes ports) attach to a bus by name; every frame is broadcast to all other ports.
//
// Timing model: each port has a transmit queue in the segment. When the wire is idle, the frames
// at the heads of the queues that are pending at that instant arbitrate: the lowest identifier
// wins (standard before extended on equal base id, data before remote), exactly as on a real
// bus. The winner occupies the wire for its exact bit time (stuffing included, FD data phase at
// the data rate) and is delivered to receivers only when its last bit has passed. Arbitration is
// done by whichever port is being polled (send or receive), under a try-lock that never waits;
// so the bus advances as long as anyone polls it. Bus load is the busy time over elapsed time.
//
// Everything after attach() is lock-free, allocation-free and syscall-free (RT-safe).
#include <cstdint>
#include <memory>
#include <string>

#include "drivers/can/can_port.hpp"
#include "drivers/can/clock.hpp"
#include "drivers/can/frame_timing.hpp"

namespace ius::can {

struct VirtualBusSegment;

struct VirtualBusOptions {
  BitRates rates;                // every attached port must agree
  bool fd = false;               // accept CAN FD frames
  bool receive_own = false;      // also deliver our own frames back (like RECV_OWN_MSGS)
  const Clock* clock = nullptr;  // default: CLOCK_MONOTONIC
};

class VirtualBusPort final : public Port {
 public:
  static constexpr int kMaxNodes = 16;
  static constexpr int kTxQueueDepth = 64;
  static constexpr int kRingSize = 2048;

  // Creates the bus if it does not exist, else attaches to it. Throws std::runtime_error naming
  // the bus and the mismatch (bit rate, FD, layout version) or the OS error. Start-up only.
  VirtualBusPort(const std::string& bus_name, const VirtualBusOptions& options);
  ~VirtualBusPort() override;
  VirtualBusPort(const VirtualBusPort&) = delete;
  VirtualBusPort& operator=(const VirtualBusPort&) = delete;

  SendStatus send(const Frame& frame) override;
  bool receive(Frame& frame) override;
  PortStatistics statistics() const override { return counters_.snapshot(); }
  bool fdEnabled() const override { return options_.fd; }
  const char* name() const override { return name_.c_str(); }

  // Runs arbitration up to the current time (send/receive do this too).
  void pump();
  // Total time the wire has been busy since the bus was created, and frames carried.
  std::int64_t busyNs() const;
  std::uint64_t framesOnWire() const;
  const BitRates& rates() const { return options_.rates; }
  std::int64_t nowNs() const { return clock_->nowNs(); }

  // Removes the named segment (tests and ius-sim shutdown). Attached ports keep their mapping.
  static void unlink(const std::string& bus_name);
  // The shared-memory object name of the bus `bus_name` (as /dev/shm lists it, with a leading
  // '/'), for checks that it was removed.
  static std::string shmObjectName(const std::string& bus_name);

 private:
  void arbitrate(std::int64_t now);

  std::string name_;
  VirtualBusOptions options_;
  const Clock* clock_;
  VirtualBusSegment* segment_ = nullptr;
  int node_ = -1;
  std::uint64_t token_ = 0;
  std::uint64_t read_pos_ = 0;
  PortCounters counters_;
};

// Measures load between two calls: busy time / elapsed time on the bus's clock.
class BusLoadMeter {
 public:
  explicit BusLoadMeter(const VirtualBusPort& port);
  // Load (0..1) since construction or the last call, and restarts the window.
  double sample();

 private:
  const VirtualBusPort& port_;
  std::int64_t start_time_;
  std::int64_t start_busy_;
};

}  // namespace ius::can
