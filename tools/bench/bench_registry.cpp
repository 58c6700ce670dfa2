#include "bench/bench_registry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bench/bench_list.hpp"

namespace ius::bench {

std::vector<Entry>& registry() {
  static std::vector<Entry> entries;
  return entries;
}

Registrar::Registrar(const char* name, BenchFunction function) {
  registry().push_back({name, function});
}

void report(std::string_view name, double value, std::string_view unit) {
  std::printf("%.*s %.6g %.*s\n", static_cast<int>(name.size()), name.data(), value,
              static_cast<int>(unit.size()), unit.data());
  std::fflush(stdout);
}

double percentile(std::vector<double>& samples, double fraction) {
  if (samples.empty()) return std::nan("");
  std::sort(samples.begin(), samples.end());
  const double position = fraction * static_cast<double>(samples.size() - 1);
  const auto lower = static_cast<std::size_t>(std::floor(position));
  const auto upper = std::min(lower + 1, samples.size() - 1);
  const double weight = position - static_cast<double>(lower);
  return samples[lower] * (1.0 - weight) + samples[upper] * weight;
}

double median(std::vector<double>& samples) { return percentile(samples, 0.5); }

}  // namespace ius::bench
