#include "ultrasound/confidence/scan_line_measure.hpp"

#include <algorithm>
#include <cmath>

namespace ius::ultrasound {

std::vector<double> scanLineCrossEntropy(const UsImage& image, const ScanLineOptions& options) {
  constexpr double e = 1e-9;
  const double log_one = std::log(1.0 + e), log_e = std::log(e);
  std::vector<double> ce(image.width, 0.0);
  const int first = std::clamp(options.first_row, 0, image.height - 1);
  const int depth = image.height - first;
  const int half = std::max(0, options.window / 2);
  for (int u = 0; u < image.width; ++u) {
    double line_max = 1.0;
    if (options.normalisation == ScanLineNormalisation::kLineMaximum) {
      for (int v = first; v < image.height; ++v)
        line_max = std::max<double>(line_max, image.at(u, v));
    }
    double sum = 0.0;
    for (int v = first; v < image.height; ++v) {
      double y_hat = 0.0;
      if (options.normalisation == ScanLineNormalisation::kLineMaximum) {
        y_hat = image.at(u, v) / line_max;
      } else {
        int total = 0, count = 0;
        for (int k = std::max(first, v - half); k <= std::min(image.height - 1, v + half); ++k) {
          total += image.at(u, k);
          ++count;
        }
        y_hat = total > options.threshold * count ? 1.0 : 0.0;
      }
      sum += y_hat * log_one + (1.0 - y_hat) * log_e;
    }
    ce[u] = -sum / depth;
  }
  return ce;
}

double centralScanLineCrossEntropy(const std::vector<double>& per_line, double central_fraction) {
  const int width = static_cast<int>(per_line.size());
  const int lines = std::max(1, static_cast<int>(std::lround(central_fraction * width)));
  const int first = (width - lines) / 2;
  double sum = 0.0;
  for (int u = first; u < first + lines; ++u) sum += per_line[u];
  return sum / lines;
}

}  // namespace ius::ultrasound
