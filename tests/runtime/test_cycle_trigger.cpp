#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <string>
#include <thread>
#include <vector>

#include "control/runtime/cycle_trigger.hpp"
#include "control/runtime/rt_thread.hpp"

using ius::runtime::CycleTick;

TEST_CASE("wall clock trigger: an absolute schedule, never early", "[runtime][trigger]") {
  const std::int64_t period = 1'000'000;
  const std::int64_t start = ius::runtime::monotonicNowNs();
  ius::runtime::WallClockTrigger trigger(period, start);
  std::int64_t expected = start;
  for (int i = 0; i < 20; ++i) {
    CycleTick tick;
    REQUIRE(trigger.waitForCycle(tick));
    expected += period;
    CHECK(tick.cycle == static_cast<std::uint64_t>(i));
    CHECK(tick.scheduled_ns == expected);
    CHECK(tick.woke_ns >= tick.scheduled_ns);  // TIMER_ABSTIME never returns early
    CHECK(tick.time_ns == tick.scheduled_ns - start);
    expected += period * static_cast<std::int64_t>(tick.skipped);
  }
  trigger.requestStop();
  CycleTick tick;
  CHECK_FALSE(trigger.waitForCycle(tick));
}

TEST_CASE("wall clock trigger: slots already past are skipped, not run back to back",
          "[runtime][trigger]") {
  const std::int64_t period = 1'000'000;
  const std::int64_t start = ius::runtime::monotonicNowNs() - 10 * period;  // 10 slots behind
  ius::runtime::WallClockTrigger trigger(period, start);
  CycleTick first;
  REQUIRE(trigger.waitForCycle(first));
  CHECK(first.scheduled_ns == start + period);
  CHECK(first.skipped == static_cast<std::uint64_t>((first.woke_ns - first.scheduled_ns) / period));
  CHECK(first.skipped >= 9);
  CycleTick second;
  REQUIRE(trigger.waitForCycle(second));
  CHECK(second.scheduled_ns ==
        first.scheduled_ns + period * static_cast<std::int64_t>(1 + first.skipped));
  CHECK(second.scheduled_ns > first.woke_ns);
}

TEST_CASE("external clock trigger: the RT loop runs in lockstep with the clock owner",
          "[runtime][trigger]") {
  ius::runtime::ExternalClockTrigger trigger(1'000'000);
  std::vector<std::int64_t> seen_times;
  seen_times.reserve(2000);
  std::atomic<int> cycles_run{0};
  std::atomic<int> ahead_of_clock{0};
  std::atomic<std::int64_t> clock_time{-1};
  std::thread rt([&] {
    CycleTick tick;
    while (trigger.waitForCycle(tick)) {
      // The cycle must see exactly the time the owner just released.
      if (tick.time_ns != clock_time.load()) ahead_of_clock.fetch_add(1);
      seen_times.push_back(tick.time_ns);
      cycles_run.fetch_add(1);
      trigger.cycleDone(tick);
    }
  });
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t t = static_cast<std::int64_t>(i) * 1'000'000;
    clock_time.store(t);
    const std::uint64_t cycle = trigger.tick(t);
    CHECK(cycle == static_cast<std::uint64_t>(i));
    trigger.waitDone(cycle);
    // Lockstep: after waitDone exactly i + 1 cycles have run, never more.
    if (cycles_run.load() != i + 1) FAIL("cycle " << i << " ran " << cycles_run.load());
  }
  trigger.requestStop();
  rt.join();
  CHECK(trigger.completed() == 1000);
  CHECK(ahead_of_clock.load() == 0);
  REQUIRE(seen_times.size() == 1000);
  for (std::size_t i = 0; i < seen_times.size(); ++i) {
    CHECK(seen_times[i] == static_cast<std::int64_t>(i) * 1'000'000);
  }
}

TEST_CASE("external clock trigger: stop releases a waiting RT thread and a waiting owner",
          "[runtime][trigger]") {
  ius::runtime::ExternalClockTrigger trigger(1'000'000);
  std::atomic<bool> rt_returned{false};
  std::thread rt([&] {
    CycleTick tick;
    while (trigger.waitForCycle(tick)) {
    }  // never cycleDone: the owner would wait forever without stop
    rt_returned.store(true);
  });
  std::thread owner([&] { trigger.waitDone(trigger.tick(0)); });
  trigger.requestStop();
  rt.join();
  owner.join();
  CHECK(rt_returned.load());
  // A requested stop is not a lost trigger: the process ends normally, not with a failure.
  CHECK_FALSE(trigger.lost());
  CHECK(std::string(trigger.lostReason()).empty());
}

TEST_CASE("rt thread: affinity applied or refused with a warning naming the CPU",
          "[runtime][rt_thread]") {
  std::atomic<int> cpu_seen{-1};
  std::atomic<int> policy_seen{-1};
  ius::runtime::RtThreadConfig config;
  config.cpu = 0;
  config.priority = 10;
  ius::runtime::RtThread thread(config, [&] {
    cpu_seen.store(sched_getcpu());
    int policy = 0;
    sched_param parameters{};
    pthread_getschedparam(pthread_self(), &policy, &parameters);
    policy_seen.store(policy);
  });
  thread.join();
  const auto& report = thread.report();
  CHECK(report.stack_prefaulted);
  REQUIRE(report.affinity_applied);  // CPU 0 always exists
  CHECK(cpu_seen.load() == 0);
  if (report.fifo_applied) {
    CHECK(policy_seen.load() == SCHED_FIFO);
  } else {
    CHECK(policy_seen.load() == SCHED_OTHER);
    REQUIRE_FALSE(report.warnings.empty());
    CHECK_THAT(report.warnings[0], Catch::Contains("SCHED_FIFO priority 10"));
  }

  ius::runtime::RtThreadConfig absent;
  absent.cpu = 1000;  // no such CPU here
  ius::runtime::RtThread degraded(absent, [] {});
  degraded.join();
  CHECK_FALSE(degraded.report().affinity_applied);
  REQUIRE(degraded.report().warnings.size() == 1);
  CHECK_THAT(degraded.report().warnings[0], Catch::Contains("rt_cpu 1000"));
}
