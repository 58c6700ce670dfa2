#include "apps/control/shared_clock_trigger.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace ius::apps {

namespace {
// A short spin first (the simulator often passes the boundary within microseconds of our last
// cycle's end when it has little to do), then futex sleeps on the clock's change counter,
// bounded so that a stop request and the loss bound are seen within a millisecond.
constexpr std::int64_t kSpinNs = 20'000;
constexpr std::int64_t kSleepBoundNs = 1'000'000;

inline void cpuRelax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace

SharedClockTrigger::SharedClockTrigger(const can::SharedClock& clock, can::SharedClock& done,
                                       std::int64_t period_ns, double lost_after_s)
    : clock_(clock),
      done_(done),
      period_ns_(period_ns),
      lost_after_ns_(static_cast<std::int64_t>(lost_after_s * 1e9)) {
  if (period_ns <= 0) {
    throw std::invalid_argument("shared clock trigger: period_ns " + std::to_string(period_ns) +
                                " is not positive");
  }
  if (!(lost_after_s > 0.0)) {
    throw std::invalid_argument("shared clock trigger: lost_after_s " +
                                std::to_string(lost_after_s) + " is not positive");
  }
}

bool SharedClockTrigger::waitForCycle(runtime::CycleTick& tick) noexcept {
  if (lost()) return false;
  if (next_ns_ < 0) next_ns_ = clock_.nowNs();  // the simulator waits at this boundary
  std::int64_t wait_start = -1;
  for (;;) {
    const std::uint32_t seen = clock_.changes();  // before the check: no change is missed
    if (clock_.nowNs() >= next_ns_) break;
    if (stop_.load(std::memory_order_relaxed)) return false;
    const std::int64_t now = runtime::monotonicNowNs();
    if (wait_start < 0) wait_start = now;
    const std::int64_t waited = now - wait_start;
    if (waited > lost_after_ns_) {
      declareLost(waited);
      return false;
    }
    if (waited < kSpinNs) {
      cpuRelax();
      continue;
    }
    clock_.waitForChange(seen, std::min(kSleepBoundNs, lost_after_ns_ - waited + 1));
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

void SharedClockTrigger::declareLost(std::int64_t waited_ns) noexcept {
  std::snprintf(lost_reason_, sizeof(lost_reason_),
                "the simulator's clock '%s' stopped at %.6f s and did not reach the next cycle "
                "(%.6f s) within %.1f s of wall time: ius-sim is gone or hung",
                clock_.name().c_str(), static_cast<double>(clock_.nowNs()) * 1e-9,
                static_cast<double>(next_ns_) * 1e-9, static_cast<double>(waited_ns) * 1e-9);
  lost_.store(true, std::memory_order_release);
}

const char* SharedClockTrigger::lostReason() const noexcept {
  return lost() ? lost_reason_ : "";
}

}  // namespace ius::apps
