// RT wake-up jitter of our loop against rt-tests' cyclictest, same priority, period and CPU, in
// one run (sequentially, so they do not compete for the CPU):
//   rt_wakeup_jitter_us_p999, control_cycle_late   (ours: runtime::RtThread + WallClockTrigger)
//   cyclictest_us_p999, cyclictest_late            (cyclictest -m -p<prio> -i<us> -a<cpu> -h)
// "late" = cycles whose wake-up came more than one period after its schedule. On a VM without
// PREEMPT_RT both are the kernel's figures; they are reported, not hidden.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/bench_registry.hpp"
#include "bench/runtime/cyclictest_histogram.hpp"
#include "control/runtime/cycle_statistics.hpp"
#include "control/runtime/cycle_trigger.hpp"
#include "control/runtime/rt_thread.hpp"

namespace {

constexpr int kSeconds = 10;

double envSeconds() {
  const char* text = std::getenv("IUS_BENCH_RT_SECONDS");  // shorter runs while developing
  return text ? std::atof(text) : kSeconds;
}

}  // namespace

IUS_BENCH(rt_wakeup_jitter) {
  using namespace ius::runtime;
  const auto& control = context.board.control;
  const auto period_ns = static_cast<std::int64_t>(1e9 / control.rate_hz + 0.5);
  const double seconds = envSeconds();
  const auto cycles = static_cast<std::uint64_t>(seconds * control.rate_hz);

  const std::string lock_warning = lockProcessMemory();
  if (!lock_warning.empty()) std::fprintf(stderr, "warning: %s\n", lock_warning.c_str());
  auto stats = std::make_unique<CycleStatistics>(period_ns);
  {
    RtThreadConfig config;
    config.name = "ius-bench-rt";
    config.cpu = control.rt_cpu;
    config.priority = control.rt_priority;
    WallClockTrigger trigger(period_ns);
    RtThread thread(config, [&] {
      CycleTick tick;
      for (std::uint64_t n = 0; n < cycles && trigger.waitForCycle(tick); ++n) {
        stats->recordWake(tick.scheduled_ns, tick.woke_ns);
        stats->recordStep(tick.woke_ns, monotonicNowNs());
        if (tick.skipped) stats->recordSkipped(tick.skipped);
      }
    });
    printRtWarnings(thread.report());
    thread.join();
  }
  const CycleSummary ours = stats->summary();
  std::fprintf(stderr, "# ours: cycles %llu, p99 %.1f us, max %.1f us, skipped %llu\n",
               static_cast<unsigned long long>(ours.cycles), ours.jitter_p99_us, ours.jitter_max_us,
               static_cast<unsigned long long>(ours.skipped_cycles));
  ius::bench::report("rt_wakeup_jitter_us_p999", ours.jitter_p999_us, "us");
  ius::bench::report("control_cycle_late", static_cast<double>(ours.late_cycles), "count");

  const long period_us = static_cast<long>(period_ns / 1000);
  const std::string command = "cyclictest -m -q -t1 -p" + std::to_string(control.rt_priority) +
                              " -i" + std::to_string(period_us) + " -a" +
                              std::to_string(control.rt_cpu) + " -D" +
                              std::to_string(static_cast<int>(seconds + 0.5)) + " -h" +
                              std::to_string(4 * period_us) + " 2>&1";
  std::fprintf(stderr, "# %s\n", command.c_str());
  std::FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  if (pipe != nullptr) {
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) output.append(buffer, n);
    pclose(pipe);
  }
  const auto histogram = ius::bench::parseCyclictestHistogram(output);
  if (!histogram) {
    std::fprintf(stderr, "# cyclictest did not run (install rt-tests): %.200s\n", output.c_str());
    return;
  }
  std::fprintf(stderr, "# cyclictest: samples %llu, p99 %.1f us, max %lld us\n",
               static_cast<unsigned long long>(histogram->total()), histogram->percentileUs(0.99),
               static_cast<long long>(histogram->max_us));
  ius::bench::report("cyclictest_us_p999", histogram->percentileUs(0.999), "us");
  ius::bench::report("cyclictest_late", static_cast<double>(histogram->countAbove(period_us)),
                     "count");
  if (histogram->percentileUs(0.999) > 0) {
    std::fprintf(stderr, "# jitter ratio ours/cyclictest p99.9: %.2f (goal <= 1.2)\n",
                 ours.jitter_p999_us / histogram->percentileUs(0.999));
  }
}
