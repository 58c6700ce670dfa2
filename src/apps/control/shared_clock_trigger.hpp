#pragma once
// The cycle trigger against ius-sim in another process: cycles start at the boundaries
// start + n * period of the simulator's shared clock, and each finished cycle is reported on
// the "<clock>_done" clock, which the simulator waits for before it moves past the next
// boundary (lockstep across processes). The wait polls the clock with short sleeps: this is
// the simulation's cycle source, never the hardware's (that is WallClockTrigger).
#include <atomic>
#include <cstdint>

#include "control/runtime/cycle_trigger.hpp"
#include "drivers/can/shared_clock.hpp"

namespace ius::apps {

class SharedClockTrigger final : public runtime::CycleTrigger {
 public:
  SharedClockTrigger(const can::Clock& clock, can::SharedClock& done, std::int64_t period_ns);
  bool waitForCycle(runtime::CycleTick& tick) noexcept override;
  void cycleDone(const runtime::CycleTick& tick) noexcept override;
  void requestStop() noexcept override { stop_.store(true, std::memory_order_relaxed); }
  std::int64_t periodNs() const noexcept override { return period_ns_; }

 private:
  const can::Clock& clock_;
  can::SharedClock& done_;
  std::int64_t period_ns_;
  std::int64_t next_ns_ = -1;
  std::uint64_t cycle_ = 0;
  std::atomic<bool> stop_{false};
};

}  // namespace ius::apps
