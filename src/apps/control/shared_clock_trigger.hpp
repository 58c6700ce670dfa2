#pragma once
// The cycle trigger against ius-sim in another process: cycles start at the boundaries
// start + n * period of the simulator's shared clock, and each finished cycle is reported on
// the "<clock>_done" clock, which the simulator waits for before it moves past the next
// boundary (lockstep across processes). This is the simulation's cycle source, never the
// hardware's (that is WallClockTrigger).
// The wait spins for up to 20 us, then sleeps on the clock's cross-process futex
// (SharedClock::waitForChange, at most 1 ms at a time), so the cycle starts within microseconds
// of the simulator reaching the boundary and a stalled simulator costs little CPU. The wait's
// only system calls are that futex wait and clock reads; cycleDone() sets the done clock, which
// wakes the simulator with one non-blocking FUTEX_WAKE when it sleeps on it. Allocation-free.
// If the clock does not reach the next boundary within `lost_after_s` of wall time the
// simulator is taken as gone (killed, hung): waitForCycle() returns false, lost() is true and
// lostReason() says which clock stopped where. The bound is wall time, not periods, because the
// simulator may run far slower than real time under load; the default (2 s) is well above any
// scheduling stall of a loaded CI machine.
#include <atomic>
#include <cstdint>

#include "control/runtime/cycle_trigger.hpp"
#include "drivers/can/shared_clock.hpp"

namespace ius::apps {

class SharedClockTrigger final : public runtime::CycleTrigger {
 public:
  static constexpr double kDefaultLostAfterS = 2.0;
  // `clock` is ius-sim's clock, `done` its "<name>_done" clock. Throws std::invalid_argument if
  // period_ns or lost_after_s is not positive.
  SharedClockTrigger(const can::SharedClock& clock, can::SharedClock& done, std::int64_t period_ns,
                     double lost_after_s = kDefaultLostAfterS);
  bool waitForCycle(runtime::CycleTick& tick) noexcept override;
  void cycleDone(const runtime::CycleTick& tick) noexcept override;
  void requestStop() noexcept override { stop_.store(true, std::memory_order_relaxed); }
  std::int64_t periodNs() const noexcept override { return period_ns_; }
  bool lost() const noexcept override { return lost_.load(std::memory_order_acquire); }
  const char* lostReason() const noexcept override;

 private:
  void declareLost(std::int64_t waited_ns) noexcept;

  const can::SharedClock& clock_;
  can::SharedClock& done_;
  std::int64_t period_ns_;
  std::int64_t lost_after_ns_;
  std::int64_t next_ns_ = -1;
  std::uint64_t cycle_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<bool> lost_{false};
  char lost_reason_[256] = {};  // written once, before lost_ is released
};

}  // namespace ius::apps
