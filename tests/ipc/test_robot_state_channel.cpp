#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <string>
#include <thread>

#include "ipc/robot_state_channel.hpp"
#include "support/alloc_counter.hpp"

using ius::ipc::RobotStateSample;

namespace {

std::string uniqueName(const char* what) {
  return "/ius-test-" + std::string(what) + "-" + std::to_string(getpid());
}

// Every field is a function of one counter, so a torn sample has fields from two counters.
RobotStateSample sampleFor(std::uint64_t n) {
  RobotStateSample s;
  s.cycle = n;
  s.monotonic_ns = static_cast<std::int64_t>(n * 1000);
  s.mode = static_cast<std::uint32_t>(n % 3);
  s.flags = static_cast<std::uint32_t>(n & 3u);
  for (int i = 0; i < 7; ++i) {
    s.q[i] = static_cast<double>(n) + i;
    s.qdot[i] = -static_cast<double>(n) - i;
    s.tau_measured[i] = 2.0 * static_cast<double>(n) + i;
    s.tau_command[i] = 3.0 * static_cast<double>(n) + i;
  }
  for (int i = 0; i < 6; ++i) s.wrench[i] = 0.5 * static_cast<double>(n) + i;
  for (int i = 0; i < 3; ++i) s.tcp_position[i] = 0.25 * static_cast<double>(n) + i;
  for (int i = 0; i < 4; ++i) s.tcp_orientation[i] = static_cast<double>(n) - i;
  return s;
}

bool consistent(const RobotStateSample& s) {
  const RobotStateSample expected = sampleFor(s.cycle);
  return s.monotonic_ns == expected.monotonic_ns && s.mode == expected.mode &&
         s.flags == expected.flags && s.q == expected.q && s.qdot == expected.qdot &&
         s.tau_measured == expected.tau_measured && s.tau_command == expected.tau_command &&
         s.wrench == expected.wrench && s.tcp_position == expected.tcp_position &&
         s.tcp_orientation == expected.tcp_orientation;
}

}  // namespace

TEST_CASE("robot state: reader sees nothing before the first publish, then the newest",
          "[ipc][robot_state]") {
  const std::string name = uniqueName("state-basic");
  ius::ipc::RobotStateWriter writer(name);
  ius::ipc::RobotStateReader reader(name);
  CHECK_FALSE(reader.latest().has_value());
  writer.publish(sampleFor(5));
  writer.publish(sampleFor(6));
  const auto sample = reader.latest();
  REQUIRE(sample.has_value());
  CHECK(sample->cycle == 6);
  CHECK(consistent(*sample));
}

TEST_CASE("robot state: a concurrent reader never sees a torn sample", "[ipc][robot_state]") {
  const std::string name = uniqueName("state-race");
  ius::ipc::RobotStateWriter writer(name);
  ius::ipc::RobotStateReader reader(name);
  constexpr std::uint64_t kWrites = 300'000;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> reads{0};
  std::uint64_t torn = 0;
  std::uint64_t went_backwards = 0;
  std::thread reading([&] {
    std::uint64_t last = 0;
    while (!done.load(std::memory_order_acquire)) {
      if (auto sample = reader.latest()) {
        ++reads;
        if (!consistent(*sample)) ++torn;
        if (sample->cycle < last) ++went_backwards;
        last = sample->cycle;
      }
    }
  });
  // At least kWrites, and on until the reader has overlapped the writer a while: on a loaded
  // machine the reader thread may not be scheduled before kWrites are done.
  std::uint64_t n = 1;
  for (; n <= kWrites || (reads.load() < 1000 && n <= 100 * kWrites); ++n) {
    writer.publish(sampleFor(n));
  }
  done.store(true, std::memory_order_release);
  reading.join();
  CHECK(reads > 0);
  CHECK(torn == 0);
  CHECK(went_backwards == 0);
  const auto last = reader.latest();
  REQUIRE(last.has_value());
  CHECK(last->cycle == n - 1);  // the newest published
}

TEST_CASE("robot state: a region with another layout is refused, naming the field",
          "[ipc][robot_state]") {
  const std::string name = uniqueName("state-bad");
  {
    auto region = ius::ipc::SharedMemoryRegion::create(name, sizeof(ius::ipc::RobotStateLayout));
    auto* layout = static_cast<ius::ipc::RobotStateLayout*>(region.data());
    layout->magic = ius::ipc::kRobotStateMagic;
    layout->version = 99;
    layout->sample_size = sizeof(RobotStateSample);
    CHECK_THROWS_WITH(ius::ipc::RobotStateReader(name), Catch::Contains("version = 99"));
    layout->magic = 42;
    CHECK_THROWS_WITH(ius::ipc::RobotStateReader(name), Catch::Contains("magic = 42"));
  }
  CHECK_THROWS_WITH(ius::ipc::RobotStateReader(name), Catch::Contains("shm_open failed"));
  CHECK_THROWS_WITH(ius::ipc::RobotStateWriter("no-slash"), Catch::Contains("'no-slash'"));
}

TEST_CASE("robot state: publish allocates nothing", "[ipc][robot_state]") {
  const std::string name = uniqueName("state-alloc");
  ius::ipc::RobotStateWriter writer(name);
  const RobotStateSample sample = sampleFor(3);
  CHECK(ius::testing::countAllocations([&] {
          for (int i = 0; i < 100; ++i) writer.publish(sample);
        }) == 0);
}
