#include "ultrasound/bmode/simulated_sweep.hpp"

#include <algorithm>
#include <cmath>

#include "ultrasound/phantom/probe_placement.hpp"

namespace ius::ultrasound {

Eigen::Isometry3d probeTImage(const board::UsProbe& probe) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = board::rotationFromRpy(probe.probe_T_image.rpy);
  t.translation() = probe.probe_T_image.xyz;
  return t;
}

namespace {

// The image's columns that show lines [first, first + count), and the image frame moved to the
// first of them (image x is along the aperture).
void cropToLines(const UsImage& image, const BmodeSimulator& simulator, int first, int count,
                 TrackedUsFrame& frame) {
  const double lines_per_column = static_cast<double>(simulator.lines()) / image.width;
  const int u0 = static_cast<int>(std::ceil((first + 0.5) / lines_per_column - 0.5));
  const int u1 = static_cast<int>(std::floor((first + count - 1 + 0.5) / lines_per_column - 0.5));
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

}  // namespace

std::vector<TrackedUsFrame> simulateRasterSweep(BmodeSimulator& simulator, const Phantom& phantom,
                                                const board::UsProbe& probe,
                                                const RasterSweepSpec& spec) {
  const Eigen::Isometry3d probe_T_image = probeTImage(probe);
  const int steps = static_cast<int>(std::floor((spec.y_to_m - spec.y_from_m) / spec.step_m)) + 1;
  std::vector<TrackedUsFrame> frames;
  frames.reserve(spec.pass_x_m.size() * steps);
  std::vector<double> coupling;
  UsImage image;
  double time = 0.0;
  std::uint64_t index = 0;
  for (std::size_t pass = 0; pass < spec.pass_x_m.size(); ++pass) {
    for (int k = 0; k < steps; ++k) {
      const int along = pass % 2 == 0 ? k : steps - 1 - k;
      const double y = spec.y_from_m + along * spec.step_m;
      const Eigen::Isometry3d phantom_T_probe =
          probeOnSurface(phantom, spec.pass_x_m[pass], y, 0.0, spec.press_m);
      time += spec.step_m / spec.speed_m_s;
      ++index;
      if (!phantom_T_probe.matrix().allFinite()) continue;  // off the dome's footprint
      simulator.couplingFromPhantom(phantom_T_probe, coupling);
      // The widest run of fully coupled lines: lines without coupling show no tissue (black to
      // the full depth) and would be compounded as if they imaged a dark region.
      int best_from = 0, best_count = 0;
      for (int i = 0; i < static_cast<int>(coupling.size());) {
        if (coupling[i] < 1.0) {
          ++i;
          continue;
        }
        int j = i;
        while (j < static_cast<int>(coupling.size()) && coupling[j] >= 1.0) ++j;
        if (j - i > best_count) {
          best_from = i;
          best_count = j - i;
        }
        i = j;
      }
      if (best_count < spec.min_coupled_lines) continue;
      simulator.render(phantom_T_probe, coupling, image, index);
      TrackedUsFrame frame;
      frame.timestamp_s = time;
      frame.base_T_image = phantom.baseTPhantom() * phantom_T_probe * probe_T_image;
      cropToLines(image, simulator, best_from, best_count, frame);
      frames.push_back(std::move(frame));
    }
  }
  return frames;
}

}  // namespace ius::ultrasound
