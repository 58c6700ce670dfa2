#include "ultrasound/compounding/volume_compounder.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace ius::ultrasound {
namespace {

void checkHoleOptions(const HoleFillingOptions& holes) {
  for (int k : holes.kernel_sizes) {
    if (k < 3 || k % 2 == 0 || k > 15) {
      throw VolumeGridError("hole filling: kernel_sizes entry " + std::to_string(k) +
                            " is not an odd size in 3..15");
    }
  }
  if (!(holes.min_known_ratio > 0.0 && holes.min_known_ratio <= 1.0)) {
    throw VolumeGridError("hole filling: min_known_ratio " + std::to_string(holes.min_known_ratio) +
                          " is not in (0, 1]");
  }
}

// Marks the voxels within `radius` (Chebyshev) of a set one: three passes of a sliding window.
std::vector<std::uint8_t> dilate(const std::vector<std::uint8_t>& mask, const Eigen::Vector3i& size,
                                 int radius) {
  std::vector<std::uint8_t> current = mask, next(mask.size());
  const std::size_t stride[3] = {1, static_cast<std::size_t>(size.x()),
                                 static_cast<std::size_t>(size.x()) * size.y()};
  std::vector<int> prefix;
  for (int axis = 0; axis < 3; ++axis) {
    const int n = size(axis);
    prefix.assign(n + 1, 0);
    const int other_a = (axis + 1) % 3, other_b = (axis + 2) % 3;
    for (int b = 0; b < size(other_b); ++b) {
      for (int a = 0; a < size(other_a); ++a) {
        const std::size_t base = a * stride[other_a] + b * stride[other_b];
        for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + current[base + i * stride[axis]];
        for (int i = 0; i < n; ++i) {
          const int lo = std::max(0, i - radius), hi = std::min(n, i + radius + 1);
          next[base + i * stride[axis]] = prefix[hi] - prefix[lo] > 0 ? 1 : 0;
        }
      }
    }
    current.swap(next);
  }
  return current;
}

}  // namespace

VolumeCompounder::VolumeCompounder(const VolumeGrid& grid, const CompoundingOptions& options)
    : grid_(grid), options_(options) {
  if (grid.count() == 0 || !(grid.spacing_m > 0.0) || (grid.size.array() <= 0).any()) {
    throw VolumeGridError("volume compounder: grid size " + std::to_string(grid.size.x()) + " x " +
                          std::to_string(grid.size.y()) + " x " + std::to_string(grid.size.z()) +
                          " at spacing_m " + std::to_string(grid.spacing_m) + " is empty");
  }
  accumulators_.assign(grid.count(), Accumulator{});
}

void VolumeCompounder::clear() {
  std::fill(accumulators_.begin(), accumulators_.end(), Accumulator{});
}

template <Interpolation kInterpolation, Compounding kCompounding>
std::size_t VolumeCompounder::splat(const TrackedUsFrame& frame) {
  const UsImage& image = frame.image;
  const Eigen::Matrix3d& rotation = frame.base_T_image.linear();
  // Voxel coordinates of pixel (u, v): c0 + u a + v b.
  const Eigen::Vector3d a = rotation.col(0) * (image.spacing_x_m / grid_.spacing_m);
  const Eigen::Vector3d b = rotation.col(1) * (image.spacing_y_m / grid_.spacing_m);
  const Eigen::Vector3d c0 = grid_.voxelCoordinates(frame.base_T_image.translation());
  const int nx = grid_.size.x(), ny = grid_.size.y(), nz = grid_.size.z();
  const std::size_t sy = static_cast<std::size_t>(nx), sz = static_cast<std::size_t>(nx) * ny;
  const float ax = static_cast<float>(a.x()), ay = static_cast<float>(a.y()),
              az = static_cast<float>(a.z());
  Accumulator* const voxels = accumulators_.data();
  std::size_t landed = 0;

  const auto accumulate = [voxels](std::size_t index, float value, float weight) {
    Accumulator& voxel = voxels[index];
    if constexpr (kCompounding == Compounding::kMean) {
      voxel.sum += weight * value;
      voxel.weight += weight;
    } else if constexpr (kCompounding == Compounding::kMaximum) {
      if (weight > 0.0f) {
        voxel.sum = voxel.weight > 0.0f ? std::max(voxel.sum, value) : value;
        voxel.weight += weight;
      }
    } else {
      if (weight > 0.0f) {
        voxel.sum = value;
        voxel.weight += weight;
      }
    }
  };

  for (int v = 0; v < image.height; ++v) {
    const Eigen::Vector3d row = c0 + v * b;
    const float rx = static_cast<float>(row.x()), ry = static_cast<float>(row.y()),
                rz = static_cast<float>(row.z());
    const std::uint8_t* pixels = image.pixels.data() + static_cast<std::size_t>(v) * image.width;
    for (int u = 0; u < image.width; ++u) {
      const float x = rx + u * ax, y = ry + u * ay, z = rz + u * az;
      const float value = pixels[u];
      if constexpr (kInterpolation == Interpolation::kNearestNeighbour) {
        // Round half up; the range test first keeps the casts defined.
        if (!(x >= -0.5f && y >= -0.5f && z >= -0.5f && x < nx - 0.5f && y < ny - 0.5f &&
              z < nz - 0.5f)) {
          continue;
        }
        const int i = static_cast<int>(x + 0.5f), j = static_cast<int>(y + 0.5f),
                  k = static_cast<int>(z + 0.5f);
        accumulate(k * sz + j * sy + i, value, 1.0f);
        ++landed;
      } else {
        if (!(x > -1.0f && y > -1.0f && z > -1.0f && x < nx && y < ny && z < nz)) continue;
        const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
        const int i = static_cast<int>(fx), j = static_cast<int>(fy), k = static_cast<int>(fz);
        const float tx = x - fx, ty = y - fy, tz = z - fz;
        const float wx[2] = {1.0f - tx, tx}, wy[2] = {1.0f - ty, ty}, wz[2] = {1.0f - tz, tz};
        if (i >= 0 && j >= 0 && k >= 0 && i + 1 < nx && j + 1 < ny && k + 1 < nz) {
          const std::size_t base = k * sz + j * sy + i;
          for (int dk = 0; dk < 2; ++dk) {
            for (int dj = 0; dj < 2; ++dj) {
              const float w = wz[dk] * wy[dj];
              const std::size_t line = base + dk * sz + dj * sy;
              accumulate(line, value, w * wx[0]);
              accumulate(line + 1, value, w * wx[1]);
            }
          }
        } else {  // on the grid's border: only the corners inside
          for (int dk = 0; dk < 2; ++dk) {
            for (int dj = 0; dj < 2; ++dj) {
              for (int di = 0; di < 2; ++di) {
                const int ii = i + di, jj = j + dj, kk = k + dk;
                if (ii < 0 || jj < 0 || kk < 0 || ii >= nx || jj >= ny || kk >= nz) continue;
                accumulate(kk * sz + jj * sy + ii, value, wz[dk] * wy[dj] * wx[di]);
              }
            }
          }
        }
        ++landed;
      }
    }
  }
  return landed;
}

std::size_t VolumeCompounder::insert(const TrackedUsFrame& frame) {
  if (!frame.pose_valid || frame.image.width <= 0 || frame.image.height <= 0 ||
      frame.image.pixels.size() !=
          static_cast<std::size_t>(frame.image.width) * frame.image.height) {
    return 0;
  }
  using I = Interpolation;
  using C = Compounding;
  const bool linear = options_.interpolation == I::kLinear;
  switch (options_.compounding) {
    case C::kMean:
      return linear ? splat<I::kLinear, C::kMean>(frame)
                    : splat<I::kNearestNeighbour, C::kMean>(frame);
    case C::kMaximum:
      return linear ? splat<I::kLinear, C::kMaximum>(frame)
                    : splat<I::kNearestNeighbour, C::kMaximum>(frame);
    case C::kLatest:
      return linear ? splat<I::kLinear, C::kLatest>(frame)
                    : splat<I::kNearestNeighbour, C::kLatest>(frame);
  }
  return 0;
}

CompoundedVolume VolumeCompounder::finish(const HoleFillingOptions& holes) const {
  checkHoleOptions(holes);
  CompoundedVolume volume;
  volume.grid = grid_;
  volume.values.assign(grid_.count(), 0);
  volume.state.assign(grid_.count(), VoxelState::kEmpty);
  // Linear splats leave tiny weights at the edge of the swept region: below 1e-3 of a pixel the
  // value is noise, so the voxel stays empty (and hole filling decides).
  constexpr float kMinWeight = 1e-3f;
  for (std::size_t i = 0; i < accumulators_.size(); ++i) {
    const Accumulator& voxel = accumulators_[i];
    if (voxel.weight < kMinWeight) continue;
    const float value =
        options_.compounding == Compounding::kMean ? voxel.sum / voxel.weight : voxel.sum;
    volume.values[i] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
    volume.state[i] = VoxelState::kObserved;
  }
  fillHoles(volume, holes);
  return volume;
}

void fillHoles(CompoundedVolume& volume, const HoleFillingOptions& holes) {
  checkHoleOptions(holes);
  const VolumeGrid& grid = volume.grid;
  const int nx = grid.size.x(), ny = grid.size.y(), nz = grid.size.z();
  std::vector<std::uint8_t> known(grid.count());
  std::vector<std::pair<std::size_t, std::uint8_t>> filled;
  for (int kernel : holes.kernel_sizes) {
    const int r = kernel / 2;
    for (std::size_t i = 0; i < known.size(); ++i) known[i] = volume.known(i) ? 1 : 0;
    const std::vector<std::uint8_t> near_known = dilate(known, grid.size, r);
    const double needed = holes.min_known_ratio * (kernel * kernel * kernel - 1);
    filled.clear();
    for (int k = 0; k < nz; ++k) {
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          const std::size_t index = grid.index(i, j, k);
          if (known[index] || !near_known[index]) continue;
          int count = 0;
          long sum = 0;
          for (int kk = std::max(0, k - r); kk <= std::min(nz - 1, k + r); ++kk) {
            for (int jj = std::max(0, j - r); jj <= std::min(ny - 1, j + r); ++jj) {
              const std::size_t line = grid.index(0, jj, kk);
              for (int ii = std::max(0, i - r); ii <= std::min(nx - 1, i + r); ++ii) {
                if (known[line + ii]) {
                  ++count;
                  sum += volume.values[line + ii];
                }
              }
            }
          }
          if (count > 0 && count >= needed) {
            filled.emplace_back(index, static_cast<std::uint8_t>((sum + count / 2) / count));
          }
        }
      }
    }
    for (const auto& [index, value] : filled) {
      volume.values[index] = value;
      volume.state[index] = VoxelState::kFilled;
    }
  }
}

}  // namespace ius::ultrasound
