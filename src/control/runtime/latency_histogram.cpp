#include "control/runtime/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace ius::runtime {

std::uint64_t LatencyHistogram::countAtOrAbove(std::int64_t threshold_ns) const noexcept {
  if (threshold_ns <= 0) return count();
  std::uint64_t total = overflow();
  for (std::int64_t bin = threshold_ns / bin_width_ns_; bin < kBins; ++bin) {
    total += binCount(static_cast<int>(bin));
  }
  return total;
}

std::int64_t LatencyHistogram::percentileNs(double fraction) const noexcept {
  const std::uint64_t n = count();
  if (n == 0) return 0;
  fraction = std::clamp(fraction, 0.0, 1.0);
  // The rank of the quantile sample, 1-based: ceil(fraction * n), at least 1.
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(fraction * n)));
  std::uint64_t seen = 0;
  for (int bin = 0; bin < kBins; ++bin) {
    seen += binCount(bin);
    if (seen >= rank) return std::min<std::int64_t>((bin + 1) * bin_width_ns_, maxNs());
  }
  return maxNs();
}

}  // namespace ius::runtime
