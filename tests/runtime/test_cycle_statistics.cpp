#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "control/runtime/cycle_statistics.hpp"
#include "support/alloc_counter.hpp"

using ius::runtime::CycleStatistics;
using ius::runtime::LatencyHistogram;

TEST_CASE("latency histogram: percentiles bracket the exact order statistic", "[runtime][stats]") {
  std::mt19937 random(3);
  std::exponential_distribution<double> latency(1.0 / 20'000.0);  // mean 20 us
  auto histogram = std::make_unique<LatencyHistogram>(1000);
  std::vector<std::int64_t> samples;
  for (int i = 0; i < 50'000; ++i) {
    const auto ns = static_cast<std::int64_t>(latency(random));
    samples.push_back(ns);
    histogram->record(ns);
  }
  std::sort(samples.begin(), samples.end());
  for (double fraction : {0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(fraction * samples.size())) - 1;
    const std::int64_t exact = samples[rank];
    const std::int64_t reported = histogram->percentileNs(fraction);
    CHECK(reported >= exact);         // an upper bin edge: conservative
    CHECK(reported <= exact + 1000);  // within one bin
  }
  CHECK(histogram->maxNs() == samples.back());
  CHECK(histogram->count() == samples.size());
  CHECK(histogram->countAtOrAbove(100'000) ==
        static_cast<std::uint64_t>(std::count_if(samples.begin(), samples.end(),
                                                 [](std::int64_t s) { return s >= 100'000; })));
}

TEST_CASE("latency histogram: samples past the range go to overflow and the max",
          "[runtime][stats]") {
  auto histogram = std::make_unique<LatencyHistogram>(1000);
  for (int i = 0; i < 999; ++i) histogram->record(5'000);
  histogram->record(28'000'000);  // 28 ms: beyond 20 ms of bins
  CHECK(histogram->overflow() == 1);
  CHECK(histogram->percentileNs(0.5) == 6'000);
  CHECK(histogram->percentileNs(1.0) == 28'000'000);
  CHECK(histogram->countAtOrAbove(1'000'000) == 1);
}

TEST_CASE("cycle statistics: overruns and late cycles match a brute-force count",
          "[runtime][stats]") {
  const std::int64_t period = 1'000'000;
  auto stats = std::make_unique<CycleStatistics>(period);
  std::mt19937 random(11);
  std::uniform_int_distribution<std::int64_t> wake(0, 3 * period);
  std::uniform_int_distribution<std::int64_t> step(0, period);
  std::uint64_t late = 0, overruns = 0;
  for (int cycle = 0; cycle < 10'000; ++cycle) {
    const std::int64_t scheduled = cycle * period;
    const std::int64_t extra = wake(random);
    const std::int64_t woke = scheduled + (cycle % 10 == 0 ? extra : extra / 10);  // some > period
    const std::int64_t sent = woke + step(random);
    stats->recordWake(scheduled, woke);
    stats->recordStep(woke, sent);
    if (woke - scheduled > period) ++late;
    if (sent - woke > period / 2) ++overruns;
  }
  CHECK(late > 0);
  CHECK(overruns > 0);
  CHECK(stats->lateCycles() == late);
  CHECK(stats->overruns() == overruns);
  const auto summary = stats->summary();
  CHECK(summary.cycles == 10'000);
  CHECK(summary.late_cycles == late);
  const std::string text = ius::runtime::formatCycleSummary(summary);
  CHECK_THAT(text, Catch::Contains("late_cycles " + std::to_string(late) + " count"));
  CHECK_THAT(text, Catch::Contains("overruns " + std::to_string(overruns) + " count"));
}

TEST_CASE("cycle statistics: recording allocates nothing", "[runtime][stats]") {
  auto stats = std::make_unique<CycleStatistics>(1'000'000);
  CHECK(ius::testing::countAllocations([&] {
          for (int i = 0; i < 1000; ++i) {
            stats->recordWake(i * 1'000'000, i * 1'000'000 + 20'000);
            stats->recordStep(i * 1'000'000 + 20'000, i * 1'000'000 + 90'000);
          }
        }) == 0);
}
