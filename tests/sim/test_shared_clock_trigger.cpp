// Issue 10 item 11 (the trigger side): ius-control's cycle source against ius-sim. A simulator
// that stops (killed, hung) must be reported as a lost trigger within the trigger's bound, with
// the clock named, and the wait must sleep (no busy spin); opening the clock before the
// simulator exists must wait with a timeout and a stop flag, and create nothing.
#include <catch2/catch.hpp>

#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "apps/control/shared_clock_trigger.hpp"
#include "drivers/can/shared_clock.hpp"

using ius::apps::SharedClockTrigger;
using ius::can::SharedClock;

namespace {

constexpr std::int64_t kPeriod = 1'000'000;

std::string uniqueName(const char* what) {
  static int counter = 0;
  return std::string("trig_") + what + "_" + std::to_string(getpid()) + "_" +
         std::to_string(counter++);
}

bool shmExists(const std::string& clock_name) {
  return std::filesystem::exists("/dev/shm" + SharedClock::shmObjectName(clock_name));
}

double threadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double monotonicS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

struct Clocks {
  Clocks() : name(uniqueName("clk")) {
    SharedClock::unlink(name);
    SharedClock::unlink(name + "_done");
    clock = std::make_unique<SharedClock>(name, 1'000'000'000);
    done = std::make_unique<SharedClock>(name + "_done", -1);
  }
  ~Clocks() {
    SharedClock::unlink(name);
    SharedClock::unlink(name + "_done");
  }
  std::string name;
  std::unique_ptr<SharedClock> clock, done;
};

}  // namespace

TEST_CASE("shared clock trigger: cycles follow the simulator clock in lockstep", "[sim][trigger]") {
  Clocks c;
  SharedClockTrigger trigger(*c.clock, *c.done, kPeriod, 5.0);
  std::atomic<bool> quit{false};
  // The simulator: moves one period once the controller reported the cycle at this boundary.
  std::thread simulator([&] {
    while (!quit.load()) {
      if (c.done->nowNs() >= c.clock->nowNs()) c.clock->advance(kPeriod);
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
  });
  ius::runtime::CycleTick tick;
  for (int i = 0; i < 20; ++i) {
    REQUIRE(trigger.waitForCycle(tick));
    CHECK(tick.cycle == static_cast<std::uint64_t>(i));
    CHECK(tick.time_ns == 1'000'000'000 + i * kPeriod);
    trigger.cycleDone(tick);
  }
  quit.store(true);
  simulator.join();
  CHECK_FALSE(trigger.lost());
  CHECK(std::string(trigger.lostReason()).empty());
}

TEST_CASE("shared clock trigger: a simulator that stops is a lost trigger and the wait sleeps",
          "[sim][trigger]") {
  Clocks c;
  const double bound_s = 0.3;
  SharedClockTrigger trigger(*c.clock, *c.done, kPeriod, bound_s);
  ius::runtime::CycleTick tick;
  REQUIRE(trigger.waitForCycle(tick));  // the boundary the simulator waits at
  trigger.cycleDone(tick);
  // The simulator is gone: its clock never reaches the next boundary.
  const double cpu_before = threadCpuS(), wall_before = monotonicS();
  CHECK_FALSE(trigger.waitForCycle(tick));
  const double cpu_s = threadCpuS() - cpu_before, wall_s = monotonicS() - wall_before;
  CHECK(trigger.lost());
  const std::string reason = trigger.lostReason();
  CHECK_THAT(reason, Catch::Contains("'" + c.name + "'"));
  CHECK_THAT(reason, Catch::Contains("ius-sim is gone or hung"));
  // Not a busy spin: the waiting thread used a small part of the time it waited (a loaded
  // machine only lowers this share).
  UNSCOPED_INFO("waited " << wall_s << " s wall, " << cpu_s << " s CPU");
  CHECK(wall_s >= bound_s);
  CHECK(cpu_s < 0.1 * wall_s);
  // Lost for good: later waits return at once, even if the clock moves again.
  c.clock->advance(kPeriod);
  CHECK_FALSE(trigger.waitForCycle(tick));
}

TEST_CASE("shared clock trigger: a stop request ends the wait and is not a loss",
          "[sim][trigger]") {
  Clocks c;
  SharedClockTrigger trigger(*c.clock, *c.done, kPeriod, 30.0);
  ius::runtime::CycleTick tick;
  REQUIRE(trigger.waitForCycle(tick));
  trigger.cycleDone(tick);
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    trigger.requestStop();
  });
  CHECK_FALSE(trigger.waitForCycle(tick));
  stopper.join();
  CHECK_FALSE(trigger.lost());
}

TEST_CASE("shared clock trigger: bad period or bound is refused with the value", "[sim][trigger]") {
  Clocks c;
  CHECK_THROWS_WITH(SharedClockTrigger(*c.clock, *c.done, 0), Catch::Contains("period_ns 0"));
  CHECK_THROWS_WITH(SharedClockTrigger(*c.clock, *c.done, kPeriod, 0.0),
                    Catch::Contains("lost_after_s"));
}

TEST_CASE("shared clock: openWhenReady waits for the creator and creates nothing itself",
          "[sim][trigger]") {
  const std::string name = uniqueName("open");
  SharedClock::unlink(name);
  std::atomic<bool> stop{false};
  SECTION("not there within the timeout: an error naming the clock, nothing left behind") {
    CHECK_THROWS_WITH(SharedClock::openWhenReady(name, 0.1, stop),
                      Catch::Contains("'" + name + "'") && Catch::Contains("ius-sim"));
    CHECK_FALSE(shmExists(name));
  }
  SECTION("a stop request ends the wait with no clock") {
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      stop.store(true);
    });
    CHECK(SharedClock::openWhenReady(name, 60.0, stop) == nullptr);
    stopper.join();
    CHECK_FALSE(shmExists(name));
  }
  SECTION("created later by the simulator: attached, with the simulator's time") {
    std::unique_ptr<SharedClock> owner;
    std::thread creator([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      owner = std::make_unique<SharedClock>(name, 7'000'000'000);
    });
    const auto clock = SharedClock::openWhenReady(name, 60.0, stop);
    creator.join();
    REQUIRE(clock != nullptr);
    CHECK(clock->nowNs() == 7'000'000'000);
    owner->advance(5);
    CHECK(clock->nowNs() == 7'000'000'005);
    CHECK(clock->name() == name);
    SharedClock::unlink(name);
    CHECK_FALSE(shmExists(name));
  }
}
