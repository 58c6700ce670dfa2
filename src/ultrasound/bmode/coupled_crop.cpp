#include "ultrasound/bmode/coupled_crop.hpp"

#include <algorithm>
#include <cmath>

namespace ius::ultrasound {

LineRun widestCoupledRun(const std::vector<double>& coupling) {
  LineRun best;
  const int n = static_cast<int>(coupling.size());
  for (int i = 0; i < n;) {
    if (coupling[i] < 1.0) {
      ++i;
      continue;
    }
    int j = i;
    while (j < n && coupling[j] >= 1.0) ++j;
    if (j - i > best.count) best = {i, j - i};
    i = j;
  }
  return best;
}

void cropToLines(const UsImage& image, const BmodeSimulator& simulator, const LineRun& run,
                 TrackedUsFrame& frame) {
  const double lines_per_column = static_cast<double>(simulator.lines()) / image.width;
  const int u0 = static_cast<int>(std::ceil((run.first + 0.5) / lines_per_column - 0.5));
  const int u1 =
      static_cast<int>(std::floor((run.first + run.count - 1 + 0.5) / lines_per_column - 0.5));
  const int width = std::max(0, u1 - u0 + 1);
  frame.image.width = width;
  frame.image.height = image.height;
  frame.image.spacing_x_m = image.spacing_x_m;
  frame.image.spacing_y_m = image.spacing_y_m;
  frame.image.pixels.resize(static_cast<std::size_t>(width) * image.height);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < width; ++u) {
      frame.image.pixels[static_cast<std::size_t>(v) * width + u] = image.at(u0 + u, v);
    }
  }
  frame.base_T_image = frame.base_T_image * Eigen::Translation3d(u0 * image.spacing_x_m, 0, 0);
}

}  // namespace ius::ultrasound
