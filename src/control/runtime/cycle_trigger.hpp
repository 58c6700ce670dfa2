#pragma once
// What starts each RT cycle. On hardware the wall clock does (absolute-time clock_nanosleep on
// CLOCK_MONOTONIC); against ius-sim the simulator's clock does, one tick per control period,
// so a whole procedure can run faster than real time in lockstep.
#include <atomic>
#include <cstdint>

namespace ius::runtime {

struct CycleTick {
  std::uint64_t cycle = 0;        // 0, 1, 2, ...
  std::int64_t scheduled_ns = 0;  // CLOCK_MONOTONIC when the cycle should have started
  std::int64_t woke_ns = 0;       // CLOCK_MONOTONIC when the RT thread actually woke
  std::int64_t time_ns = 0;       // the cycle's time on its own clock (wall or simulated)
  std::uint64_t skipped = 0;      // schedule slots skipped before this one (late wake-up)
};

std::int64_t monotonicNowNs() noexcept;

class CycleTrigger {
 public:
  virtual ~CycleTrigger() = default;
  // RT. Blocks until the next cycle; false when stopped or lost (the loop then exits).
  virtual bool waitForCycle(CycleTick& tick) noexcept = 0;
  // RT. The cycle's work is done (its command was sent): lockstep clocks may advance.
  virtual void cycleDone(const CycleTick& /*tick*/) noexcept {}
  // Any thread. Makes waitForCycle() return false soon (within a period).
  virtual void requestStop() noexcept = 0;
  virtual std::int64_t periodNs() const noexcept = 0;
  // Any thread. True once the cycle source itself is gone (e.g. the simulator's clock stopped
  // for longer than the trigger's bound): waitForCycle() then returns false for good, and the
  // process must report lostReason() and end with a failure, not wait for a signal.
  virtual bool lost() const noexcept { return false; }
  // Why the trigger was lost (a complete sentence naming the source); "" while not lost.
  virtual const char* lostReason() const noexcept { return ""; }
};

// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) on start + n * period. After a late wake-up
// the missed slots are skipped (as cyclictest does) rather than run back to back.
class WallClockTrigger final : public CycleTrigger {
 public:
  // The first cycle is scheduled one period after `start_ns` (default: now).
  explicit WallClockTrigger(std::int64_t period_ns, std::int64_t start_ns = -1);
  bool waitForCycle(CycleTick& tick) noexcept override;
  void requestStop() noexcept override { stop_.store(true, std::memory_order_relaxed); }
  std::int64_t periodNs() const noexcept override { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_;
  std::int64_t start_ns_;
  std::uint64_t cycle_ = 0;
  std::atomic<bool> stop_{false};
};

// Driven by an external clock (the simulator's): the clock owner calls tick() with its time,
// the RT thread wakes, runs the cycle and reports cycleDone(); waitDone() lets the owner step
// in lockstep. Built on C++20 atomic wait/notify (futex), no locks.
class ExternalClockTrigger final : public CycleTrigger {
 public:
  explicit ExternalClockTrigger(std::int64_t period_ns) : period_ns_(period_ns) {}
  bool waitForCycle(CycleTick& tick) noexcept override;
  void cycleDone(const CycleTick& tick) noexcept override;
  void requestStop() noexcept override;
  std::int64_t periodNs() const noexcept override { return period_ns_; }

  // Clock owner: releases one cycle at simulated time `time_ns`. Returns its cycle number.
  std::uint64_t tick(std::int64_t time_ns) noexcept;
  // Clock owner: blocks until cycle `cycle` reported done (or the trigger was stopped).
  void waitDone(std::uint64_t cycle) noexcept;
  // Cycles completed so far.
  std::uint64_t completed() const noexcept {
    return done_.load(std::memory_order_acquire) & ~kStoppedBit;
  }

 private:
  static constexpr std::uint64_t kStoppedBit = 1ull << 63;
  std::int64_t period_ns_;
  std::atomic<std::uint64_t> ticks_{0};  // cycles released
  std::atomic<std::uint64_t> done_{0};   // cycles completed
  std::atomic<std::int64_t> tick_time_ns_{0};
  std::atomic<std::int64_t> tick_mono_ns_{0};
  std::atomic<bool> stop_{false};
  std::uint64_t taken_ = 0;  // RT side: cycles handed to the loop
};

}  // namespace ius::runtime
