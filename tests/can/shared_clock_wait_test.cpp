// SharedClock::waitForChange, the futex wait of the lockstep (issue 13 item 5): a set() in
// another process wakes a sleeper, a change between reading changes() and the wait is never
// missed, a wait without a change ends at its timeout, and moving the time with
// setWithoutWake() counts no change.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <string>

#include "drivers/can/shared_clock.hpp"

using ius::can::SharedClock;

namespace {

std::string uniqueClock(const char* what) {
  static int counter = 0;
  return std::string("cwait_") + what + "_" + std::to_string(getpid()) + "_" +
         std::to_string(counter++);
}

double monotonicS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

constexpr std::int64_t kLongTimeoutNs = 20'000'000'000;  // far beyond any wake

}  // namespace

TEST_CASE("shared clock wait: a set in another process wakes the sleeper", "[can][clock]") {
  const std::string name = uniqueClock("wake");
  SharedClock::unlink(name);
  SharedClock clock(name, 1000);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    SharedClock attached(name);
    usleep(50'000);  // the parent is asleep by now
    attached.set(2000);
    _exit(0);
  }
  const std::uint32_t seen = clock.changes();
  const double start = monotonicS();
  while (clock.nowNs() != 2000 && monotonicS() - start < 10.0) {
    clock.waitForChange(seen, kLongTimeoutNs);
  }
  const double waited = monotonicS() - start;
  CHECK(clock.nowNs() == 2000);
  CHECK(clock.changes() != seen);
  // Woken by the set, not by the timeout (20 s): functional, not a speed figure.
  CHECK(waited < 10.0);
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  CHECK(WIFEXITED(status));
  SharedClock::unlink(name);
}

TEST_CASE("shared clock wait: a change after reading changes() is not missed", "[can][clock]") {
  const std::string name = uniqueClock("race");
  SharedClock::unlink(name);
  SharedClock clock(name, 0);
  const std::uint32_t seen = clock.changes();
  clock.advance(1);  // between the read and the wait: the wait must not sleep
  const double start = monotonicS();
  clock.waitForChange(seen, kLongTimeoutNs);
  CHECK(monotonicS() - start < 10.0);
  CHECK(clock.changes() == seen + 1);
  SharedClock::unlink(name);
}

TEST_CASE("shared clock wait: no change ends the wait at its timeout and sub-steps are silent",
          "[can][clock]") {
  const std::string name = uniqueClock("timeout");
  SharedClock::unlink(name);
  SharedClock clock(name, 0);
  const std::uint32_t seen = clock.changes();
  clock.setWithoutWake(500);  // the simulator's sub-steps: the time moves, no change counted
  CHECK(clock.nowNs() == 500);
  CHECK(clock.changes() == seen);
  clock.waitForChange(seen, 30'000'000);  // 30 ms: returns, with nothing changed
  CHECK(clock.changes() == seen);
  clock.waitForChange(seen, 0);  // a bound of zero returns at once
  SharedClock::unlink(name);
}
