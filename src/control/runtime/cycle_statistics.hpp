#pragma once
// Latency statistics of the RT cycle, recorded lock-free by the RT thread, read by anyone:
//   wake-up jitter: actual wake-up minus scheduled wake-up (what cyclictest measures);
//   step time:      wake-up to the command being sent (our own work);
//   overrun:        a step longer than half a period (its budget: the rest is the bus's);
//   late cycle:     a wake-up later than one whole period after its schedule (the kernel's).
#include <cstdint>
#include <filesystem>
#include <string>

#include "control/runtime/latency_histogram.hpp"

namespace ius::runtime {

struct CycleSummary {
  std::int64_t period_ns = 0;
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t late_cycles = 0;
  std::uint64_t skipped_cycles = 0;  // schedule slots skipped after a late wake-up
  double jitter_mean_us = 0, jitter_p99_us = 0, jitter_p999_us = 0, jitter_max_us = 0;
  double step_mean_us = 0, step_p99_us = 0, step_p999_us = 0, step_max_us = 0;
};

class CycleStatistics {
 public:
  explicit CycleStatistics(std::int64_t period_ns);

  // RT, noexcept, no allocation.
  void recordWake(std::int64_t scheduled_ns, std::int64_t woke_ns) noexcept;
  void recordStep(std::int64_t woke_ns, std::int64_t command_sent_ns) noexcept;
  void recordSkipped(std::uint64_t slots) noexcept;

  std::int64_t periodNs() const noexcept { return period_ns_; }
  const LatencyHistogram& jitter() const noexcept { return jitter_; }
  const LatencyHistogram& stepTime() const noexcept { return step_; }
  std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  std::uint64_t lateCycles() const noexcept { return late_.load(std::memory_order_relaxed); }

  CycleSummary summary() const;

 private:
  std::int64_t period_ns_;
  LatencyHistogram jitter_{1000};  // 1 us bins, 20 ms range
  LatencyHistogram step_{1000};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint64_t> late_{0};
  std::atomic<std::uint64_t> skipped_{0};
};

// One line per figure, `name value unit`, for the exit print and the export file.
std::string formatCycleSummary(const CycleSummary& summary);
// Writes the summary and the non-empty jitter and step-time bins (`jitter_bin_us <lower> <n>`)
// to `path`. Returns an error message or an empty string.
std::string exportCycleStatistics(const CycleStatistics& statistics,
                                  const std::filesystem::path& path);

}  // namespace ius::runtime
