#include "control/runtime/cycle_trigger.hpp"

#include <time.h>

#include <cerrno>

namespace ius::runtime {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

timespec toTimespec(std::int64_t ns) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(ns / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(ns % kNsPerSecond);
  return ts;
}

}  // namespace

std::int64_t monotonicNowNs() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

WallClockTrigger::WallClockTrigger(std::int64_t period_ns, std::int64_t start_ns)
    : period_ns_(period_ns),
      next_ns_(start_ns < 0 ? monotonicNowNs() : start_ns),
      start_ns_(next_ns_) {}

bool WallClockTrigger::waitForCycle(CycleTick& tick) noexcept {
  if (stop_.load(std::memory_order_relaxed)) return false;
  next_ns_ += period_ns_;
  const timespec wake = toTimespec(next_ns_);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
  }
  tick.woke_ns = monotonicNowNs();
  tick.scheduled_ns = next_ns_;
  tick.time_ns = next_ns_ - start_ns_;
  tick.cycle = cycle_++;
  // Keep the absolute schedule: if we woke after later slots had passed, skip them.
  tick.skipped = 0;
  while (next_ns_ + period_ns_ <= tick.woke_ns) {
    next_ns_ += period_ns_;
    ++tick.skipped;
  }
  return !stop_.load(std::memory_order_relaxed);
}

bool ExternalClockTrigger::waitForCycle(CycleTick& tick) noexcept {
  for (;;) {
    if (stop_.load(std::memory_order_acquire)) return false;
    const std::uint64_t released = ticks_.load(std::memory_order_acquire);
    if (released > taken_) break;
    ticks_.wait(released, std::memory_order_acquire);
  }
  if (stop_.load(std::memory_order_acquire)) return false;  // the stop bumped ticks_
  tick.woke_ns = monotonicNowNs();
  tick.scheduled_ns = tick_mono_ns_.load(std::memory_order_acquire);
  tick.time_ns = tick_time_ns_.load(std::memory_order_acquire);
  tick.cycle = taken_++;
  tick.skipped = 0;
  return true;
}

void ExternalClockTrigger::cycleDone(const CycleTick& /*tick*/) noexcept {
  done_.fetch_add(1, std::memory_order_acq_rel);  // cycles complete in order: count them
  done_.notify_all();
}

void ExternalClockTrigger::requestStop() noexcept {
  stop_.store(true, std::memory_order_release);
  // Change both counters, so a waiter that checked stop_ just before cannot sleep on a value
  // that will never change again; the stop bit on done_ is masked off by completed().
  ticks_.fetch_add(1, std::memory_order_acq_rel);
  ticks_.notify_all();
  done_.fetch_or(kStoppedBit, std::memory_order_acq_rel);
  done_.notify_all();
}

std::uint64_t ExternalClockTrigger::tick(std::int64_t time_ns) noexcept {
  tick_time_ns_.store(time_ns, std::memory_order_relaxed);
  tick_mono_ns_.store(monotonicNowNs(), std::memory_order_relaxed);
  const std::uint64_t cycle = ticks_.fetch_add(1, std::memory_order_acq_rel);
  ticks_.notify_one();
  return cycle;
}

void ExternalClockTrigger::waitDone(std::uint64_t cycle) noexcept {
  for (;;) {
    const std::uint64_t done = done_.load(std::memory_order_acquire);
    if ((done & ~kStoppedBit) > cycle || stop_.load(std::memory_order_acquire)) return;
    done_.wait(done, std::memory_order_acquire);
  }
}

}  // namespace ius::runtime
