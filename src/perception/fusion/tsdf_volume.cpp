#include "perception/fusion/tsdf_volume.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include "perception/core/parallel_for.hpp"

namespace ius::perception {
namespace {
constexpr int kTile = 8;  // pixels per side of a depth min/max tile
}

TsdfVolume::TsdfVolume(const TsdfRoi& roi, const TsdfOptions& options)
    : roi_(roi), options_(options) {
  if (!(options_.voxel_m > 0.0)) {
    throw std::invalid_argument("fusion.voxel_m = " + std::to_string(options_.voxel_m) +
                                " must be positive");
  }
  if (!(options_.truncation_m > options_.voxel_m)) {
    throw std::invalid_argument("fusion.truncation_m = " + std::to_string(options_.truncation_m) +
                                " must exceed the voxel size");
  }
  for (int a = 0; a < 3; ++a) {
    n_[a] = static_cast<int>(std::ceil(roi_.size_m[a] / options_.voxel_m - 1e-9));
    if (n_[a] < 2 || n_[a] > 512) {
      throw std::invalid_argument("fusion ROI axis " + std::to_string(a) + " has " +
                                  std::to_string(n_[a]) + " voxels (need 2..512)");
    }
  }
  const size_t count = static_cast<size_t>(n_[0]) * n_[1] * n_[2];
  tsdf_.assign(count, 1.0f);
  weight_.assign(count, 0.0f);
}

void TsdfVolume::integrate(const RgbdFrame& frame, const CameraIntrinsics& k) {
  if (frame.depth.type() != CV_16UC1 || frame.depth.cols != k.width ||
      frame.depth.rows != k.height) {
    throw std::invalid_argument(
        "TsdfVolume::integrate: depth must be CV_16UC1 of the intrinsics' size");
  }
  const int w = k.width, h = k.height;
  const int tw = (w + kTile - 1) / kTile, th = (h + kTile - 1) / kTile;
  depth_m_.resize(static_cast<size_t>(w) * h);
  tile_min_.assign(static_cast<size_t>(tw) * th, std::numeric_limits<float>::max());
  tile_max_.assign(static_cast<size_t>(tw) * th, -1.0f);
  const float unit = static_cast<float>(frame.depth_unit_m);
  for (int v = 0; v < h; ++v) {
    const std::uint16_t* row = frame.depth.ptr<std::uint16_t>(v);
    float* out = depth_m_.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const float d = row[u] * unit;
      out[u] = d;
      if (row[u] == 0) continue;
      const size_t t = static_cast<size_t>(v / kTile) * tw + u / kTile;
      tile_min_[t] = std::min(tile_min_[t], d);
      tile_max_[t] = std::max(tile_max_[t], d);
    }
  }

  // grid -> camera, scaled so that voxel indices map directly.
  const Eigen::Isometry3d cam_T_grid = frame.base_T_camera.inverse() * roi_.base_T_grid;
  const Eigen::Matrix3f R = (cam_T_grid.linear() * options_.voxel_m).cast<float>();
  const Eigen::Vector3f t0 =
      (cam_T_grid.translation() +
       cam_T_grid.linear() * Eigen::Vector3d::Constant(0.5 * options_.voxel_m))
          .cast<float>();
  const float fx = float(k.fx), fy = float(k.fy), cx = float(k.cx), cy = float(k.cy);
  const float trunc = float(options_.truncation_m), inv_trunc = 1.0f / trunc;
  const float max_weight = options_.max_weight;
  const int bx = (n_[0] + kBrick - 1) / kBrick, by = (n_[1] + kBrick - 1) / kBrick,
            bz = (n_[2] + kBrick - 1) / kBrick;
  std::atomic<std::uint64_t> updated{0};

  parallelForDynamic(bx * by * bz, options_.threads, 16, [&](int begin, int end) {
    std::uint64_t local_updates = 0;
    for (int b = begin; b < end; ++b) {
      const int ib = (b % bx) * kBrick, jb = ((b / bx) % by) * kBrick,
                kb = (b / (bx * by)) * kBrick;
      const int ie = std::min(n_[0], ib + kBrick), je = std::min(n_[1], jb + kBrick),
                ke = std::min(n_[2], kb + kBrick);
      // Brick bounds in the camera: depth range and pixel rectangle of its 8 corners.
      float zmin = std::numeric_limits<float>::max(), zmax = -zmin;
      float umin = zmin, umax = -zmin, vmin = zmin, vmax = -zmin;
      bool behind = false;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3f p =
            R * Eigen::Vector3f(float((c & 1) ? ie - 1 : ib), float((c & 2) ? je - 1 : jb),
                                float((c & 4) ? ke - 1 : kb)) +
            t0;
        zmin = std::min(zmin, p.z());
        zmax = std::max(zmax, p.z());
        if (p.z() <= 1e-3f) {
          behind = true;
          break;
        }
        const float u = fx * p.x() / p.z() + cx, v = fy * p.y() / p.z() + cy;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
      if (behind) continue;  // the ROI never contains the camera in practice
      const int tu0 = std::max(0, int(std::floor(umin)) / kTile),
                tu1 = std::min(tw - 1, int(std::ceil(umax)) / kTile);
      const int tv0 = std::max(0, int(std::floor(vmin)) / kTile),
                tv1 = std::min(th - 1, int(std::ceil(vmax)) / kTile);
      if (umax < 0 || vmax < 0 || umin > w - 1 || vmin > h - 1) continue;
      float dmin = std::numeric_limits<float>::max(), dmax = -1.0f;
      for (int tv = tv0; tv <= tv1; ++tv) {
        for (int tu = tu0; tu <= tu1; ++tu) {
          dmin = std::min(dmin, tile_min_[static_cast<size_t>(tv) * tw + tu]);
          dmax = std::max(dmax, tile_max_[static_cast<size_t>(tv) * tw + tu]);
        }
      }
      if (dmax < 0.0f) continue;                                  // no depth there
      if (dmax - zmin < -trunc || dmin - zmax > trunc) continue;  // no voxel in the band

      for (int kk = kb; kk < ke; ++kk) {
        for (int jj = jb; jj < je; ++jj) {
          const Eigen::Vector3f row0 = R.col(1) * float(jj) + R.col(2) * float(kk) + t0;
          const size_t base = index(0, jj, kk);
          for (int ii = ib; ii < ie; ++ii) {
            const Eigen::Vector3f p = row0 + R.col(0) * float(ii);
            if (p.z() <= 0.0f) continue;
            const float inv_z = 1.0f / p.z();
            const int u = int(fx * p.x() * inv_z + cx + 0.5f);
            const int v = int(fy * p.y() * inv_z + cy + 0.5f);
            if (u < 0 || v < 0 || u >= w || v >= h) continue;
            const float d = depth_m_[static_cast<size_t>(v) * w + u];
            if (d <= 0.0f) continue;
            const float sdf = d - p.z();
            if (sdf < -trunc || sdf > trunc) continue;
            const size_t idx = base + ii;
            const float wv = weight_[idx];
            tsdf_[idx] = (tsdf_[idx] * wv + sdf * inv_trunc) / (wv + 1.0f);
            weight_[idx] = std::min(max_weight, wv + 1.0f);
            ++local_updates;
          }
        }
      }
    }
    updated += local_updates;
  });
  updated_ += updated.load();
}

}  // namespace ius::perception
