#pragma once
// A fixed-bin histogram of durations in nanoseconds, recorded lock-free from the RT thread and
// read from any thread. Bins are [i*w, (i+1)*w) for i < kBins; anything longer lands in the
// overflow count (its maximum is still tracked), so percentiles beyond the range report the max.
#include <array>
#include <atomic>
#include <cstdint>

namespace ius::runtime {

class LatencyHistogram {
 public:
  static constexpr int kBins = 20'000;

  explicit LatencyHistogram(std::int64_t bin_width_ns = 1000) : bin_width_ns_(bin_width_ns) {}

  // RT: wait-free, no allocation. Negative durations (clock steps) count as 0.
  void record(std::int64_t duration_ns) noexcept {
    if (duration_ns < 0) duration_ns = 0;
    const std::int64_t bin = duration_ns / bin_width_ns_;
    if (bin < kBins) {
      bins_[static_cast<std::size_t>(bin)].fetch_add(1, std::memory_order_relaxed);
    } else {
      overflow_.fetch_add(1, std::memory_order_relaxed);
    }
    count_.fetch_add(1, std::memory_order_relaxed);
    sum_ns_.fetch_add(static_cast<std::uint64_t>(duration_ns), std::memory_order_relaxed);
    std::int64_t max = max_ns_.load(std::memory_order_relaxed);
    while (duration_ns > max &&
           !max_ns_.compare_exchange_weak(max, duration_ns, std::memory_order_relaxed)) {
    }
  }

  std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }
  std::uint64_t overflow() const noexcept { return overflow_.load(std::memory_order_relaxed); }
  std::int64_t maxNs() const noexcept { return max_ns_.load(std::memory_order_relaxed); }
  std::int64_t binWidthNs() const noexcept { return bin_width_ns_; }
  std::uint64_t binCount(int bin) const noexcept {
    return bins_[static_cast<std::size_t>(bin)].load(std::memory_order_relaxed);
  }
  double meanNs() const noexcept {
    const std::uint64_t n = count();
    return n == 0 ? 0.0 : static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) / n;
  }
  // Samples at or above `threshold_ns` (bin resolution: whole bins from threshold's bin up).
  std::uint64_t countAtOrAbove(std::int64_t threshold_ns) const noexcept;

  // The upper edge of the bin holding the `fraction` quantile (0..1), in ns; the maximum if
  // that quantile is in the overflow; 0 if empty. Upper edges make the figure conservative.
  std::int64_t percentileNs(double fraction) const noexcept;

 private:
  std::int64_t bin_width_ns_;
  std::array<std::atomic<std::uint64_t>, kBins> bins_{};
  std::atomic<std::uint64_t> overflow_{0};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_ns_{0};
  std::atomic<std::int64_t> max_ns_{0};
};

}  // namespace ius::runtime
