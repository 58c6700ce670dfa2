#include "ultrasound/compounding/inclusion_metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>

namespace ius::ultrasound {
namespace {

// Mean over the known voxels of the (2 r + 1)^3 box around each known voxel (separable sums).
std::vector<float> smoothKnown(const CompoundedVolume& volume, int radius) {
  const VolumeGrid& grid = volume.grid;
  const std::size_t n = grid.count();
  std::vector<float> sum(n), count(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool known = volume.known(i);
    sum[i] = known ? volume.values[i] : 0.0f;
    count[i] = known ? 1.0f : 0.0f;
  }
  if (radius > 0) {
    const std::size_t stride[3] = {1, static_cast<std::size_t>(grid.size.x()),
                                   static_cast<std::size_t>(grid.size.x()) * grid.size.y()};
    std::vector<double> prefix_sum, prefix_count;
    for (int axis = 0; axis < 3; ++axis) {
      const int len = grid.size(axis);
      prefix_sum.assign(len + 1, 0.0);
      prefix_count.assign(len + 1, 0.0);
      const int other_a = (axis + 1) % 3, other_b = (axis + 2) % 3;
      for (int b = 0; b < grid.size(other_b); ++b) {
        for (int a = 0; a < grid.size(other_a); ++a) {
          const std::size_t base = a * stride[other_a] + b * stride[other_b];
          for (int i = 0; i < len; ++i) {
            prefix_sum[i + 1] = prefix_sum[i] + sum[base + i * stride[axis]];
            prefix_count[i + 1] = prefix_count[i] + count[base + i * stride[axis]];
          }
          for (int i = 0; i < len; ++i) {
            const int lo = std::max(0, i - radius), hi = std::min(len, i + radius + 1);
            sum[base + i * stride[axis]] = static_cast<float>(prefix_sum[hi] - prefix_sum[lo]);
            count[base + i * stride[axis]] =
                static_cast<float>(prefix_count[hi] - prefix_count[lo]);
          }
        }
      }
    }
  }
  std::vector<float> smoothed(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    if (volume.known(i) && count[i] > 0.0f) smoothed[i] = sum[i] / count[i];
  }
  return smoothed;
}

double histogramQuantile(const std::vector<double>& histogram, double fraction) {
  double total = 0.0;
  for (double h : histogram) total += h;
  double cumulative = 0.0;
  for (std::size_t bin = 0; bin < histogram.size(); ++bin) {
    cumulative += histogram[bin];
    if (cumulative >= fraction * total) return static_cast<double>(bin);
  }
  return static_cast<double>(histogram.size() - 1);
}

}  // namespace

double otsuThreshold(const std::vector<double>& histogram) {
  double total = 0.0, total_moment = 0.0;
  for (std::size_t bin = 0; bin < histogram.size(); ++bin) {
    total += histogram[bin];
    total_moment += bin * histogram[bin];
  }
  double best_variance = -1.0, best_bin = 0.0;
  double weight_low = 0.0, moment_low = 0.0;
  for (std::size_t bin = 0; bin + 1 < histogram.size(); ++bin) {
    weight_low += histogram[bin];
    moment_low += bin * histogram[bin];
    const double weight_high = total - weight_low;
    if (weight_low <= 0.0 || weight_high <= 0.0) continue;
    const double mean_low = moment_low / weight_low;
    const double mean_high = (total_moment - moment_low) / weight_high;
    const double variance =
        weight_low * weight_high * (mean_low - mean_high) * (mean_low - mean_high);
    if (variance > best_variance) {
      best_variance = variance;
      best_bin = static_cast<double>(bin);
    }
  }
  return best_bin + 0.5;  // bins above best_bin are the bright class
}

double InclusionReport::centroidErrorMax(double min_diameter_m) const {
  double worst = 0.0;
  for (const InclusionScore& score : inclusions) {
    if (score.true_voxels > 0 && score.equivalent_diameter_m > min_diameter_m) {
      worst = std::max(worst, score.centroid_error_m);
    }
  }
  return worst;
}

double InclusionReport::diceMin(double min_diameter_m) const {
  double worst = 1.0;
  bool any = false;
  for (const InclusionScore& score : inclusions) {
    if (score.true_voxels > 0 && score.equivalent_diameter_m > min_diameter_m) {
      worst = std::min(worst, score.dice);
      any = true;
    }
  }
  return any ? worst : 0.0;
}

InclusionReport evaluateInclusions(const CompoundedVolume& volume,
                                   const std::function<int(const Eigen::Vector3d&)>& ground_truth,
                                   const SegmentationOptions& options) {
  const VolumeGrid& grid = volume.grid;
  const std::size_t n = grid.count();
  const int nx = grid.size.x(), ny = grid.size.y(), nz = grid.size.z();
  InclusionReport report;

  // 1. Thresholds on the smoothed known voxels.
  const std::vector<float> smoothed = smoothKnown(volume, options.smoothing_radius_voxels);
  std::vector<double> histogram(256, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (volume.known(i)) histogram[std::clamp(std::lround(smoothed[i]), 0L, 255L)] += 1.0;
  }
  report.background_median = histogramQuantile(histogram, 0.5);
  std::vector<double> deviation(256, 0.0);
  for (int bin = 0; bin < 256; ++bin) {
    deviation[static_cast<std::size_t>(std::abs(bin - report.background_median))] += histogram[bin];
  }
  report.background_sigma = 1.4826 * std::max(0.5, histogramQuantile(deviation, 0.5));
  report.bright_threshold =
      options.method == ThresholdMethod::kOtsu
          ? otsuThreshold(histogram)
          : report.background_median + options.bright_sigmas * report.background_sigma;
  report.dark_threshold =
      options.dark_sigmas > 0.0
          ? report.background_median - options.dark_sigmas * report.background_sigma
          : -1.0;
  // Class per voxel: +1 bright, -1 dark, 0 neither (or unknown).
  std::vector<std::int8_t> voxel_class(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!volume.known(i)) continue;
    if (smoothed[i] > report.bright_threshold) voxel_class[i] = 1;
    if (smoothed[i] < report.dark_threshold) voxel_class[i] = -1;
  }

  // 2. 6-connected components of each class.
  std::vector<int> label(n, 0);  // 0: none, > 0: component
  std::vector<std::size_t> component_size{0};
  std::vector<Eigen::Vector3d> component_sum{Eigen::Vector3d::Zero()};
  std::vector<bool> component_dark{false};
  std::vector<std::size_t> stack;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (label[seed] != 0 || voxel_class[seed] == 0) continue;
    const std::int8_t cls = voxel_class[seed];
    const int id = static_cast<int>(component_size.size());
    component_size.push_back(0);
    component_sum.push_back(Eigen::Vector3d::Zero());
    component_dark.push_back(cls < 0);
    label[seed] = id;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::size_t index = stack.back();
      stack.pop_back();
      const int i = static_cast<int>(index % nx);
      const int j = static_cast<int>((index / nx) % ny);
      const int k = static_cast<int>(index / (static_cast<std::size_t>(nx) * ny));
      ++component_size[id];
      component_sum[id] += grid.centre(i, j, k);
      const int neighbours[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                    {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
      for (const auto& c : neighbours) {
        if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= nx || c[1] >= ny || c[2] >= nz) continue;
        const std::size_t next = grid.index(c[0], c[1], c[2]);
        if (label[next] != 0 || voxel_class[next] != cls) continue;
        label[next] = id;
        stack.push_back(next);
      }
    }
  }
  // Half-contrast boundary: a blurred step edge lies where the value is halfway between the
  // background and the inside, so each component keeps only its voxels beyond that level (when
  // it is stricter than the class threshold): high-contrast inclusions are not grown by the
  // smoothing and the PSF.
  if (options.refine_at_half_contrast) {
    std::vector<std::array<std::uint32_t, 256>> component_histogram(component_size.size());
    for (auto& h : component_histogram) h.fill(0);
    for (std::size_t i = 0; i < n; ++i) {
      if (label[i] > 0)
        ++component_histogram[label[i]][std::clamp(std::lround(smoothed[i]), 0L, 255L)];
    }
    std::vector<double> level(component_size.size(), 0.0);
    for (std::size_t id = 1; id < component_size.size(); ++id) {
      std::size_t cumulative = 0, bin = 0;
      for (; bin < 256; ++bin) {
        cumulative += component_histogram[id][bin];
        if (2 * cumulative >= component_size[id]) break;
      }
      const double half = 0.5 * (report.background_median + static_cast<double>(bin));
      level[id] = component_dark[id] ? std::min(report.dark_threshold, half)
                                     : std::max(report.bright_threshold, half);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const int id = label[i];
      if (id == 0) continue;
      const bool beyond = component_dark[id] ? smoothed[i] < level[id] : smoothed[i] > level[id];
      if (beyond) continue;
      label[i] = 0;
      --component_size[id];
      const int x = static_cast<int>(i % nx);
      const int y = static_cast<int>((i / nx) % ny);
      const int z = static_cast<int>(i / (static_cast<std::size_t>(nx) * ny));
      component_sum[id] -= grid.centre(x, y, z);
    }
  }
  std::vector<bool> kept(component_size.size(), false);
  for (std::size_t id = 1; id < component_size.size(); ++id) {
    kept[id] = component_size[id] >= options.min_component_voxels;
    if (kept[id]) ++report.component_count;
  }

  // 3. The true masks, and their overlap with each component.
  std::vector<std::size_t> true_voxels, observed_voxels;
  std::vector<Eigen::Vector3d> true_sum;
  std::vector<std::map<int, std::size_t>> overlap;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const Eigen::Vector3d centre = grid.centre(i, j, k);
        const int inclusion = ground_truth(centre);
        if (inclusion < 0) continue;
        const auto slot = static_cast<std::size_t>(inclusion);
        if (slot >= true_voxels.size()) {
          true_voxels.resize(slot + 1, 0);
          observed_voxels.resize(slot + 1, 0);
          true_sum.resize(slot + 1, Eigen::Vector3d::Zero());
          overlap.resize(slot + 1);
        }
        const std::size_t index = grid.index(i, j, k);
        ++true_voxels[slot];
        true_sum[slot] += centre;
        if (volume.known(index)) ++observed_voxels[slot];
        if (label[index] > 0 && kept[label[index]]) ++overlap[slot][label[index]];
      }
    }
  }

  // 4. Scores.
  const double voxel_volume = std::pow(grid.spacing_m, 3);
  report.inclusions.resize(true_voxels.size());
  for (std::size_t slot = 0; slot < true_voxels.size(); ++slot) {
    InclusionScore& score = report.inclusions[slot];
    score.inclusion = static_cast<int>(slot);
    score.true_voxels = true_voxels[slot];
    if (score.true_voxels == 0) continue;
    score.true_centroid_m = true_sum[slot] / static_cast<double>(score.true_voxels);
    score.equivalent_diameter_m =
        std::cbrt(6.0 * score.true_voxels * voxel_volume / std::numbers::pi);
    score.observed_fraction =
        static_cast<double>(observed_voxels[slot]) / static_cast<double>(score.true_voxels);
    score.centroid_error_m = std::numeric_limits<double>::infinity();
    int best = 0;
    for (const auto& [id, count] : overlap[slot]) {
      if (count > score.overlap_voxels) {
        score.overlap_voxels = count;
        best = id;
      }
    }
    if (best == 0) continue;
    score.found = true;
    score.dark = component_dark[best];
    score.segmented_voxels = component_size[best];
    score.segmented_centroid_m = component_sum[best] / static_cast<double>(component_size[best]);
    score.centroid_error_m = (score.segmented_centroid_m - score.true_centroid_m).norm();
    score.dice = 2.0 * score.overlap_voxels /
                 static_cast<double>(score.segmented_voxels + score.true_voxels);
  }
  return report;
}

}  // namespace ius::ultrasound
