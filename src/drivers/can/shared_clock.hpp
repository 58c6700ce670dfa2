#pragma once
// A simulated clock in POSIX shared memory: one process (the simulator) moves it, every other
// process attached to the same name reads it. Virtual buses given this clock run every attached
// process in lockstep on simulated time. Reading and setting are lock-free and syscall-free.
#include <atomic>
#include <cstdint>
#include <string>

#include "drivers/can/clock.hpp"

namespace ius::can {

class SharedClock final : public Clock {
 public:
  // Creates the clock if missing (starting at start_ns), else attaches and keeps its time.
  // Throws std::runtime_error naming the clock and the OS error.
  explicit SharedClock(const std::string& name, std::int64_t start_ns = 0);
  ~SharedClock() override;
  SharedClock(const SharedClock&) = delete;
  SharedClock& operator=(const SharedClock&) = delete;

  std::int64_t nowNs() const override { return now_->load(std::memory_order_acquire); }
  void set(std::int64_t now_ns) { now_->store(now_ns, std::memory_order_release); }
  void advance(std::int64_t delta_ns) { now_->fetch_add(delta_ns, std::memory_order_acq_rel); }

  static void unlink(const std::string& name);

 private:
  std::atomic<std::int64_t>* now_ = nullptr;
};

}  // namespace ius::can
