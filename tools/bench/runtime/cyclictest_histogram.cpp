#include "bench/runtime/cyclictest_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

namespace ius::bench {

std::uint64_t CyclictestHistogram::total() const {
  std::uint64_t n = overflows;
  for (auto b : bins) n += b;
  return n;
}

double CyclictestHistogram::percentileUs(double fraction) const {
  const std::uint64_t n = total();
  if (n == 0) return 0.0;
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(fraction * n)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    seen += bins[i];
    if (seen >= rank)
      return std::min<double>(static_cast<double>(i + 1), static_cast<double>(max_us));
  }
  return static_cast<double>(max_us);
}

std::uint64_t CyclictestHistogram::countAbove(std::int64_t threshold_us) const {
  std::uint64_t n = overflows;
  for (std::size_t i = static_cast<std::size_t>(threshold_us) + 1; i < bins.size(); ++i)
    n += bins[i];
  return n;
}

std::optional<CyclictestHistogram> parseCyclictestHistogram(std::string_view output) {
  CyclictestHistogram histogram;
  bool any = false;
  std::size_t start = 0;
  while (start < output.size()) {
    std::size_t end = output.find('\n', start);
    if (end == std::string_view::npos) end = output.size();
    const std::string line(output.substr(start, end - start));
    start = end + 1;
    if (line.rfind("# Histogram Overflows:", 0) == 0) {
      histogram.overflows = std::strtoull(line.c_str() + 22, nullptr, 10);
    } else if (line.rfind("# Max Latencies:", 0) == 0) {
      histogram.max_us = std::strtoll(line.c_str() + 16, nullptr, 10);
    } else if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0]))) {
      char* rest = nullptr;
      const auto bin = std::strtoull(line.c_str(), &rest, 10);
      const auto count = std::strtoull(rest, nullptr, 10);
      if (bin >= histogram.bins.size()) histogram.bins.resize(bin + 1, 0);
      histogram.bins[bin] = count;
      any = true;
    }
  }
  if (!any) return std::nullopt;
  return histogram;
}

}  // namespace ius::bench
