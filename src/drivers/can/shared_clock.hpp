#pragma once
// A simulated clock in POSIX shared memory: one process (the simulator) creates and moves it,
// every other process attached to the same name reads it. Virtual buses given this clock run
// every attached process in lockstep on simulated time. Reading is lock-free and syscall-free;
// setting is too unless another process sleeps in waitForChange(), which it then wakes (one
// FUTEX_WAKE: non-blocking).
// Waiting: waitForChange() sleeps on a cross-process futex (not FUTEX_PRIVATE: the word is in
// the shared segment) on the clock's change counter, so a process waiting for the other side
// of the lockstep wakes within microseconds of the change instead of a sleep's granularity
// (60-100 us on a VM). It is always bounded by its timeout, so callers keep their own loss
// bounds and stop flags.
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

  std::int64_t nowNs() const override { return segment_->now.load(std::memory_order_acquire); }
  // Move the time, count a change and wake the processes sleeping in waitForChange().
  void set(std::int64_t now_ns) noexcept;
  void advance(std::int64_t delta_ns) noexcept;
  // Moves the time only: for the mover's intermediate times nobody waits for (ius-sim's
  // sub-steps within a control period); it calls set() at the times others wait for.
  void setWithoutWake(std::int64_t now_ns) noexcept {
    segment_->now.store(now_ns, std::memory_order_release);
  }

  // How many times the clock was set or advanced (wraps): read it, check the condition waited
  // for, then waitForChange(that value, ...) if it does not hold yet; no change is missed.
  std::uint32_t changes() const noexcept {
    return segment_->changes.load(std::memory_order_seq_cst);
  }
  // Sleeps until the clock has changed after changes() read `seen`, at most timeout_ns of wall
  // time. May return early (a signal, a spurious wake): callers re-check what they wait for.
  // Allocation-free; one futex system call (none if the change already happened).
  void waitForChange(std::uint32_t seen, std::int64_t timeout_ns) const noexcept;
  const std::string& name() const { return name_; }

  // Removes the named region (its creator at shutdown; tests). Attached mappings stay valid.
  static void unlink(const std::string& name);
  // The /dev/shm object name of the clock `name` (for checks that it was removed).
  static std::string shmObjectName(const std::string& name);

 private:
  struct AttachOnly {};
  // Attaches to an existing, initialised region; nullptr if there is none (yet).
  static std::unique_ptr<SharedClock> tryAttach(const std::string& name);
  // The shared segment: the time, its creator's ready flag, the change counter (the futex
  // word) and the number of sleepers in waitForChange() (so that set() wakes only when needed).
  struct Segment {
    std::atomic<std::int64_t> now;
    std::atomic<std::uint32_t> ready;
    std::atomic<std::uint32_t> changes;
    std::atomic<std::uint32_t> waiters;
  };
  SharedClock(AttachOnly, const std::string& name, Segment* segment);
  void changed() noexcept;

  std::string name_;
  Segment* segment_ = nullptr;
};

}  // namespace ius::can
