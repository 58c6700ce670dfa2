#include "control/runtime/cycle_statistics.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace ius::runtime {

CycleStatistics::CycleStatistics(std::int64_t period_ns) : period_ns_(period_ns) {}

void CycleStatistics::recordWake(std::int64_t scheduled_ns, std::int64_t woke_ns) noexcept {
  const std::int64_t latency = woke_ns - scheduled_ns;
  jitter_.record(latency);
  if (latency > period_ns_) late_.fetch_add(1, std::memory_order_relaxed);
}

void CycleStatistics::recordStep(std::int64_t woke_ns, std::int64_t command_sent_ns) noexcept {
  const std::int64_t step = command_sent_ns - woke_ns;
  step_.record(step);
  if (2 * step > period_ns_) overruns_.fetch_add(1, std::memory_order_relaxed);
}

void CycleStatistics::recordSkipped(std::uint64_t slots) noexcept {
  skipped_.fetch_add(slots, std::memory_order_relaxed);
}

CycleSummary CycleStatistics::summary() const {
  CycleSummary s;
  s.period_ns = period_ns_;
  s.cycles = jitter_.count();
  s.overruns = overruns();
  s.late_cycles = lateCycles();
  s.skipped_cycles = skipped_.load(std::memory_order_relaxed);
  s.jitter_mean_us = jitter_.meanNs() * 1e-3;
  s.jitter_p99_us = static_cast<double>(jitter_.percentileNs(0.99)) * 1e-3;
  s.jitter_p999_us = static_cast<double>(jitter_.percentileNs(0.999)) * 1e-3;
  s.jitter_max_us = static_cast<double>(jitter_.maxNs()) * 1e-3;
  s.step_mean_us = step_.meanNs() * 1e-3;
  s.step_p99_us = static_cast<double>(step_.percentileNs(0.99)) * 1e-3;
  s.step_p999_us = static_cast<double>(step_.percentileNs(0.999)) * 1e-3;
  s.step_max_us = static_cast<double>(step_.maxNs()) * 1e-3;
  return s;
}

std::string formatCycleSummary(const CycleSummary& s) {
  char text[1024];
  std::snprintf(text, sizeof(text),
                "period_us %.1f us\ncycles %llu count\noverruns %llu count\n"
                "late_cycles %llu count\nskipped_cycles %llu count\n"
                "wakeup_jitter_mean_us %.1f us\nwakeup_jitter_p99_us %.1f us\n"
                "wakeup_jitter_p999_us %.1f us\nwakeup_jitter_max_us %.1f us\n"
                "step_time_mean_us %.1f us\nstep_time_p99_us %.1f us\n"
                "step_time_p999_us %.1f us\nstep_time_max_us %.1f us\n",
                static_cast<double>(s.period_ns) * 1e-3, static_cast<unsigned long long>(s.cycles),
                static_cast<unsigned long long>(s.overruns),
                static_cast<unsigned long long>(s.late_cycles),
                static_cast<unsigned long long>(s.skipped_cycles), s.jitter_mean_us,
                s.jitter_p99_us, s.jitter_p999_us, s.jitter_max_us, s.step_mean_us, s.step_p99_us,
                s.step_p999_us, s.step_max_us);
  return text;
}

std::string exportCycleStatistics(const CycleStatistics& statistics,
                                  const std::filesystem::path& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) return "cannot write '" + path.string() + "': " + std::strerror(errno);
  std::fputs(formatCycleSummary(statistics.summary()).c_str(), file);
  const auto dumpBins = [file](const char* name, const LatencyHistogram& histogram) {
    for (int bin = 0; bin < LatencyHistogram::kBins; ++bin) {
      const std::uint64_t n = histogram.binCount(bin);
      if (n == 0) continue;
      std::fprintf(file, "%s %.1f %llu\n", name,
                   static_cast<double>(bin * histogram.binWidthNs()) * 1e-3,
                   static_cast<unsigned long long>(n));
    }
    std::fprintf(file, "%s_overflow %llu\n", name,
                 static_cast<unsigned long long>(histogram.overflow()));
  };
  dumpBins("jitter_bin_us", statistics.jitter());
  dumpBins("step_bin_us", statistics.stepTime());
  const bool ok = std::fclose(file) == 0;
  return ok ? std::string() : "cannot finish writing '" + path.string() + "'";
}

}  // namespace ius::runtime
