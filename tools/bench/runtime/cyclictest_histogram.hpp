#pragma once
// Parses the output of `cyclictest -q -h<bins>`: lines "<us> <count>[ <count>...]" (one column
// per thread; the first is used), "# Histogram Overflows: <n>" and "# Max Latencies: <us>".
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace ius::bench {

struct CyclictestHistogram {
  std::vector<std::uint64_t> bins;  // bins[i]: samples with latency i us
  std::uint64_t overflows = 0;
  std::int64_t max_us = 0;
  std::uint64_t total() const;
  // Same convention as runtime::LatencyHistogram: the upper edge of the quantile's bin (us),
  // capped by the maximum; the maximum if the quantile is in the overflow.
  double percentileUs(double fraction) const;
  // Samples whose latency exceeded `threshold_us` (bins above it plus overflows).
  std::uint64_t countAbove(std::int64_t threshold_us) const;
};

std::optional<CyclictestHistogram> parseCyclictestHistogram(std::string_view output);

}  // namespace ius::bench
