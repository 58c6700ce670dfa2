#pragma once
// The time a port, the CANopen master and the F/T driver run on. On hardware it is
// CLOCK_MONOTONIC; in the simulator it is the simulated clock, so a whole procedure can run in
// lockstep faster than real time. Implementations must be callable from the RT thread.
#include <atomic>
#include <cstdint>

namespace ius::can {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t nowNs() const = 0;
};

class MonotonicClock final : public Clock {
 public:
  std::int64_t nowNs() const override;
  static const MonotonicClock& instance();
};

// A clock that moves only when told to (tests and in-process lockstep).
class ManualClock final : public Clock {
 public:
  explicit ManualClock(std::int64_t start_ns = 0) : now_(start_ns) {}
  std::int64_t nowNs() const override { return now_.load(std::memory_order_acquire); }
  void set(std::int64_t now_ns) { now_.store(now_ns, std::memory_order_release); }
  void advance(std::int64_t delta_ns) { now_.fetch_add(delta_ns, std::memory_order_acq_rel); }

 private:
  std::atomic<std::int64_t> now_;
};

inline constexpr std::int64_t kNsPerUs = 1000;
inline constexpr std::int64_t kNsPerMs = 1000000;
inline constexpr std::int64_t kNsPerS = 1000000000;

}  // namespace ius::can
