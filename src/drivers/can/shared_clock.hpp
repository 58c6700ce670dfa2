#pragma once
// A simulated clock in POSIX shared memory: one process (the simulator) creates and moves it,
// every other process attached to the same name reads it. Virtual buses given this clock run
// every attached process in lockstep on simulated time. Reading and setting are lock-free and
// syscall-free.
// Lifetime: the creator unlinks the name when it ends (unlink()); attached processes keep their
// mapping. A process that only reads the clock opens it with openWhenReady(), which never
// creates it (so it leaves nothing behind) and gives up on a timeout or a stop flag.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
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

  // Attaches to a clock another process has created and initialised, waiting for it with short
  // sleeps (10 ms). Returns nullptr as soon as `stop` is set; throws std::runtime_error naming
  // the clock and the timeout if it is not there within timeout_s wall seconds. Never creates.
  static std::unique_ptr<SharedClock> openWhenReady(const std::string& name, double timeout_s,
                                                    const std::atomic<bool>& stop);
  // The same with any stop condition (e.g. "a signal was caught"), polled every 10 ms.
  static std::unique_ptr<SharedClock> openWhenReady(const std::string& name, double timeout_s,
                                                    const std::function<bool()>& stop_requested);

  std::int64_t nowNs() const override { return now_->load(std::memory_order_acquire); }
  void set(std::int64_t now_ns) { now_->store(now_ns, std::memory_order_release); }
  void advance(std::int64_t delta_ns) { now_->fetch_add(delta_ns, std::memory_order_acq_rel); }
  const std::string& name() const { return name_; }

  // Removes the named region (its creator at shutdown; tests). Attached mappings stay valid.
  static void unlink(const std::string& name);
  // The /dev/shm object name of the clock `name` (for checks that it was removed).
  static std::string shmObjectName(const std::string& name);

 private:
  struct AttachOnly {};
  // Attaches to an existing, initialised region; nullptr if there is none (yet).
  static std::unique_ptr<SharedClock> tryAttach(const std::string& name);
  SharedClock(AttachOnly, const std::string& name, std::atomic<std::int64_t>* now);

  std::string name_;
  std::atomic<std::int64_t>* now_ = nullptr;
};

}  // namespace ius::can
