#include <catch2/catch.hpp>
#include <string>

#include "bench/runtime/cyclictest_histogram.hpp"

TEST_CASE("cyclictest histogram: parsed as rt-tests prints it", "[runtime][bench]") {
  // 10 samples: 6 at 20 us, 2 at 30 us, 1 at 1500 us, 1 overflow (max 28000 us).
  std::string output =
      "# /dev/cpu_dma_latency set to 0us\n# Histogram\n";
  for (int us = 0; us < 2000; ++us) {
    char line[32];
    const int count = us == 20 ? 6 : us == 30 ? 2 : us == 1500 ? 1 : 0;
    std::snprintf(line, sizeof(line), "%06d %06d\n", us, count);
    output += line;
  }
  output +=
      "# Total: 000000010\n# Min Latencies: 00020\n# Avg Latencies: 02900\n"
      "# Max Latencies: 28000\n# Histogram Overflows: 00001\n"
      "# Histogram Overflow at cycle number:\n# Thread 0: 00007\n";
  const auto histogram = ius::bench::parseCyclictestHistogram(output);
  REQUIRE(histogram.has_value());
  CHECK(histogram->bins.size() == 2000);
  CHECK(histogram->total() == 10);
  CHECK(histogram->overflows == 1);
  CHECK(histogram->max_us == 28000);
  CHECK(histogram->percentileUs(0.5) == 21.0);   // upper edge of the 20 us bin
  CHECK(histogram->percentileUs(0.8) == 31.0);
  CHECK(histogram->percentileUs(0.9) == 1501.0);
  CHECK(histogram->percentileUs(0.999) == 28000.0);  // in the overflow: the max
  CHECK(histogram->countAbove(1000) == 2);            // late at 1 kHz: 1500 us and the overflow
  CHECK(histogram->countAbove(25) == 4);  // two at 30 us, 1500 us, the overflow
  CHECK_FALSE(ius::bench::parseCyclictestHistogram("cyclictest: command not found\n"));
}
