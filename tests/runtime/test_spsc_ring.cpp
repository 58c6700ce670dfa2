#include <catch2/catch.hpp>
#include <cstdint>
#include <thread>

#include "control/runtime/spsc_ring.hpp"
#include "support/alloc_counter.hpp"

using ius::runtime::SpscRing;

TEST_CASE("spsc ring: capacity, FIFO order, full and empty", "[runtime][spsc]") {
  SpscRing<int> ring(5);
  CHECK(ring.capacity() == 8);
  int value = -1;
  CHECK_FALSE(ring.tryPop(value));
  for (int i = 0; i < 8; ++i) CHECK(ring.tryPush(i));
  CHECK_FALSE(ring.tryPush(99));
  CHECK(ring.sizeApprox() == 8);
  for (int i = 0; i < 8; ++i) {
    REQUIRE(ring.tryPop(value));
    CHECK(value == i);
  }
  CHECK_FALSE(ring.tryPop(value));
  // Wrap-around many times.
  for (int i = 0; i < 100; ++i) {
    CHECK(ring.tryPush(i));
    REQUIRE(ring.tryPop(value));
    CHECK(value == i);
  }
}

TEST_CASE("spsc ring: a concurrent producer and consumer lose and reorder nothing",
          "[runtime][spsc]") {
  SpscRing<std::uint64_t> ring(64);
  constexpr std::uint64_t kItems = 500'000;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kItems; ++i) {
      while (!ring.tryPush(i)) std::this_thread::yield();
    }
  });
  std::uint64_t expected = 1;
  std::uint64_t out_of_order = 0;
  while (expected <= kItems) {
    std::uint64_t value = 0;
    if (!ring.tryPop(value)) continue;
    if (value != expected) ++out_of_order;
    expected = value + 1;
  }
  producer.join();
  CHECK(out_of_order == 0);
  CHECK(expected == kItems + 1);
}

TEST_CASE("spsc ring: push and pop allocate nothing", "[runtime][spsc]") {
  SpscRing<double> ring(16);
  double value = 0;
  CHECK(ius::testing::countAllocations([&] {
          for (int i = 0; i < 1000; ++i) {
            ring.tryPush(i);
            ring.tryPop(value);
          }
        }) == 0);
}
