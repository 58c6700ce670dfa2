#include "apps/control/shared_clock_trigger.hpp"

#include <time.h>

namespace ius::apps {

SharedClockTrigger::SharedClockTrigger(const can::Clock& clock, can::SharedClock& done,
                                       std::int64_t period_ns)
    : clock_(clock), done_(done), period_ns_(period_ns) {}

bool SharedClockTrigger::waitForCycle(runtime::CycleTick& tick) noexcept {
  if (next_ns_ < 0) next_ns_ = clock_.nowNs();  // the simulator waits at this boundary
  while (clock_.nowNs() < next_ns_) {
    if (stop_.load(std::memory_order_relaxed)) return false;
    timespec pause{0, 5000};
    nanosleep(&pause, nullptr);
  }
  if (stop_.load(std::memory_order_relaxed)) return false;
  tick.cycle = cycle_++;
  tick.time_ns = next_ns_;
  // In lockstep the cycle is due when the simulator reaches it: no wall-clock schedule.
  tick.woke_ns = runtime::monotonicNowNs();
  tick.scheduled_ns = tick.woke_ns;
  tick.skipped = 0;
  return true;
}

void SharedClockTrigger::cycleDone(const runtime::CycleTick& tick) noexcept {
  done_.set(tick.time_ns);
  next_ns_ = tick.time_ns + period_ns_;
}

}  // namespace ius::apps
