// Issue 13 item 5: ius-control's lockstep cycle source with the futex wait, on a thread whose
// system calls are guarded as test_rt_cycle_proof guards the RT thread, plus futex: against a
// simulator thread that sleeps on the done clock's futex and moves the clock in sub-steps that
// wake no one, the trigger runs every cycle in order, allocates nothing and makes no system
// call outside {clock_nanosleep, nanosleep, clock_gettime, gettimeofday, futex}.
// Its own executable: the guarded thread cannot end normally and is parked until the exit.
#include <catch2/catch.hpp>

#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "apps/control/shared_clock_trigger.hpp"
#include "drivers/can/shared_clock.hpp"
#include "support/alloc_counter.hpp"
#include "support/syscall_guard.hpp"

using namespace ius;

TEST_CASE("futex lockstep trigger: every cycle in order with no allocation and only futex added",
          "[trigger][futex]") {
  constexpr std::int64_t kStartNs = can::kNsPerS, kPeriodNs = 1'000'000, kSubStepNs = 25'000;
  constexpr int kCycles = 3000;
  const std::string name = "ctfutex" + std::to_string(::getpid());
  can::SharedClock::unlink(name);
  can::SharedClock::unlink(name + "_done");
  can::SharedClock clock(name, kStartNs);
  can::SharedClock done(name + "_done", -1);
  apps::SharedClockTrigger trigger(clock, done, kPeriodNs);

  testing::AllocationCensus census;
  std::atomic<long> tid{0};
  std::atomic<bool> guarded{false}, finished{false};
  std::atomic<int> cycles{0}, out_of_order{0};
  std::atomic<std::size_t> allocations{0};
  std::thread rt([&] {
    tid.store(static_cast<long>(::syscall(SYS_gettid)));
    guarded.store(testing::SyscallGuard::install(
        {SYS_clock_nanosleep, SYS_nanosleep, SYS_clock_gettime, SYS_gettimeofday, SYS_futex}));
    const std::size_t before = census.allocationsOf(tid.load());
    runtime::CycleTick tick;
    for (int n = 0; n < kCycles && trigger.waitForCycle(tick); ++n) {
      if (tick.time_ns != kStartNs + n * kPeriodNs || tick.cycle != static_cast<std::uint64_t>(n))
        out_of_order.fetch_add(1);
      trigger.cycleDone(tick);
      cycles.fetch_add(1);
    }
    allocations.store(census.allocationsOf(tid.load()) - before);
    finished.store(true);
    testing::SyscallGuard::parkForever();
  });
  rt.detach();

  // The simulator: wait for the cycle at the boundary (spin-free: futex only), then a period
  // in sub-steps that move the time silently, and the boundary that wakes the trigger.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (int n = 0; n < kCycles && std::chrono::steady_clock::now() < deadline; ++n) {
    const std::int64_t t = clock.nowNs();
    for (;;) {
      const std::uint32_t seen = done.changes();
      if (done.nowNs() >= t || finished.load()) break;
      done.waitForChange(seen, 1'000'000);
    }
    if (finished.load()) break;
    for (std::int64_t s = t + kSubStepNs; s < t + kPeriodNs; s += kSubStepNs) {
      clock.setWithoutWake(s);
    }
    clock.set(t + kPeriodNs);
  }
  while (!finished.load() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(finished.load());
  REQUIRE(guarded.load());
  CHECK(cycles.load() == kCycles);
  CHECK(out_of_order.load() == 0);
  CHECK_FALSE(trigger.lost());
  CHECK(allocations.load() == 0);
  for (int i = 0; i < static_cast<int>(testing::SyscallGuard::trapped()) && i < 8; ++i) {
    UNSCOPED_INFO("trapped syscall " << testing::SyscallGuard::trappedNumber(i));
  }
  CHECK(testing::SyscallGuard::trapped() == 0);
  can::SharedClock::unlink(name);
  can::SharedClock::unlink(name + "_done");
}
