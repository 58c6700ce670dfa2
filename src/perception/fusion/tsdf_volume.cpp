#include "perception/fusion/tsdf_volume.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "perception/core/parallel_for.hpp"

namespace ius::perception {
namespace {

constexpr int kTile = 8;  // pixels per side of a depth min/max tile

bool sameIntrinsics(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.distortion == b.distortion;
}

}  // namespace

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
  if (!(options_.min_depth_m >= 0.0)) {
    throw std::invalid_argument("fusion.min_depth_m = " + std::to_string(options_.min_depth_m) +
                                " must be >= 0");
  }
  if (!(options_.max_depth_m == 0.0 || options_.max_depth_m > options_.min_depth_m)) {
    throw std::invalid_argument("fusion.max_depth_m = " + std::to_string(options_.max_depth_m) +
                                " must be 0 (none) or above min_depth_m");
  }
  for (int a = 0; a < 3; ++a) {
    const double n = std::ceil(roi_.size_m[a] / options_.voxel_m - 1e-9);
    if (!(n >= 2 && n <= kMaxVoxelsPerAxis)) {
      throw std::invalid_argument("fusion ROI axis " + std::to_string(a) + " has " +
                                  std::to_string(n) + " voxels (need 2.." +
                                  std::to_string(kMaxVoxelsPerAxis) + ")");
    }
    n_[a] = static_cast<int>(n);
    nb_[a] = (n_[a] + kBrick - 1) / kBrick;
  }
}

int TsdfVolume::findBrick(int bi, int bj, int bk) const {
  if (bi < 0 || bj < 0 || bk < 0 || bi >= nb_[0] || bj >= nb_[1] || bk >= nb_[2]) return -1;
  const auto it = brick_index_.find(brickKey(bi, bj, bk));
  return it == brick_index_.end() ? -1 : it->second;
}

int TsdfVolume::allocate(int bi, int bj, int bk) {
  auto [it, inserted] =
      brick_index_.try_emplace(brickKey(bi, bj, bk), static_cast<int>(brick_coords_.size()));
  if (inserted) {
    const std::size_t b = brick_coords_.size();
    brick_coords_.emplace_back(bi, bj, bk);
    if (b % kChunkBricks == 0) {
      tsdf_.emplace_back(new float[kChunkBricks * kBrickVoxels]);
      weight_.emplace_back(new float[kChunkBricks * kBrickVoxels]);
      if (options_.integrate_color)
        rgb_.emplace_back(new std::uint8_t[kChunkBricks * kBrickVoxels * 3]);
    }
    std::fill_n(slot(tsdf_, b, kBrickVoxels), kBrickVoxels, 1.0f);
    std::fill_n(slot(weight_, b, kBrickVoxels), kBrickVoxels, 0.0f);
    if (options_.integrate_color) std::fill_n(slot(rgb_, b, 3 * kBrickVoxels), 3 * kBrickVoxels, 0);
  }
  return it->second;
}

int TsdfVolume::voxelBrick(int i, int j, int k, int& offset) const {
  if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) return -1;
  const int b = findBrick(i / kBrick, j / kBrick, k / kBrick);
  offset = ((k % kBrick) * kBrick + (j % kBrick)) * kBrick + (i % kBrick);
  return b;
}

float TsdfVolume::tsdf(int i, int j, int k) const {
  int offset = 0;
  const int b = voxelBrick(i, j, k, offset);
  return b < 0 ? 1.0f : slot(tsdf_, static_cast<size_t>(b), kBrickVoxels)[offset];
}

float TsdfVolume::weight(int i, int j, int k) const {
  int offset = 0;
  const int b = voxelBrick(i, j, k, offset);
  return b < 0 ? 0.0f : slot(weight_, static_cast<size_t>(b), kBrickVoxels)[offset];
}

std::array<std::uint8_t, 3> TsdfVolume::color(int i, int j, int k) const {
  int offset = 0;
  const int b = voxelBrick(i, j, k, offset);
  if (b < 0 || rgb_.empty()) return {0, 0, 0};
  const std::uint8_t* c = slot(rgb_, static_cast<size_t>(b), 3 * kBrickVoxels) + 3 * offset;
  return {c[0], c[1], c[2]};
}

std::size_t TsdfVolume::memoryBytes() const {
  // Voxel chunks; the brick list; the hash map's nodes (key, value, next pointer) and buckets.
  const std::size_t per_chunk = kChunkBricks * kBrickVoxels;
  const std::size_t voxels = (tsdf_.size() + weight_.size()) * per_chunk * sizeof(float) +
                             rgb_.size() * per_chunk * 3 +
                             brick_coords_.capacity() * sizeof(Eigen::Vector3i);
  const std::size_t index =
      brick_index_.size() * (sizeof(std::uint64_t) + sizeof(int) + 2 * sizeof(void*)) +
      brick_index_.bucket_count() * sizeof(void*);
  return voxels + index;
}

void TsdfVolume::integrate(const RgbdFrame& frame, const CameraIntrinsics& k) {
  if (frame.depth.type() != CV_16UC1 || frame.depth.cols != k.width ||
      frame.depth.rows != k.height) {
    throw std::invalid_argument(
        "TsdfVolume::integrate: depth must be CV_16UC1 of the intrinsics' size");
  }
  const bool fuse_color = options_.integrate_color && !frame.color.empty();
  cv::Mat rgb;
  if (fuse_color) {
    if (frame.color.size() != frame.depth.size()) {
      throw std::invalid_argument("TsdfVolume::integrate: colour size differs from depth size");
    }
    switch (frame.color.type()) {
      case CV_8UC3:
        cv::cvtColor(frame.color, rgb, cv::COLOR_BGR2RGB);
        break;
      case CV_8UC4:
        cv::cvtColor(frame.color, rgb, cv::COLOR_BGRA2RGB);
        break;
      case CV_8UC1:
        cv::cvtColor(frame.color, rgb, cv::COLOR_GRAY2RGB);
        break;
      default:
        throw std::invalid_argument("TsdfVolume::integrate: colour type " +
                                    std::to_string(frame.color.type()) +
                                    " is not CV_8UC1, CV_8UC3 or CV_8UC4");
    }
    colored_ = true;
  }
  const int w = k.width, h = k.height;
  if (rays_.empty() || !sameIntrinsics(rays_for_, k)) {
    rays_.resize(static_cast<size_t>(w) * h);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const Eigen::Vector3d r = k.ray(u, v);
        rays_[static_cast<size_t>(v) * w + u] = Eigen::Vector2f(float(r.x()), float(r.y()));
      }
    }
    rays_for_ = k;
  }

  // Depth in metres with the cut-off applied, and per-tile min/max for brick culling.
  const int tw = (w + kTile - 1) / kTile, th = (h + kTile - 1) / kTile;
  depth_m_.resize(static_cast<size_t>(w) * h);
  tile_min_.assign(static_cast<size_t>(tw) * th, std::numeric_limits<float>::max());
  tile_max_.assign(static_cast<size_t>(tw) * th, -1.0f);
  const float unit = static_cast<float>(frame.depth_unit_m);
  const float dmin_cut = float(options_.min_depth_m);
  const float dmax_cut =
      options_.max_depth_m > 0.0 ? float(options_.max_depth_m) : std::numeric_limits<float>::max();
  for (int v = 0; v < h; ++v) {
    const std::uint16_t* row = frame.depth.ptr<std::uint16_t>(v);
    float* out = depth_m_.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      float d = row[u] * unit;
      if (row[u] == 0 || d < dmin_cut || d > dmax_cut) d = 0.0f;
      out[u] = d;
      if (d <= 0.0f) continue;
      const size_t t = static_cast<size_t>(v / kTile) * tw + u / kTile;
      tile_min_[t] = std::min(tile_min_[t], d);
      tile_max_[t] = std::max(tile_max_[t], d);
    }
  }

  const float trunc = float(options_.truncation_m), inv_trunc = 1.0f / trunc;

  // 1. Allocation: bricks the truncation band of each pixel passes through (in the ROI).
  const Eigen::Isometry3d grid_T_cam = roi_.base_T_grid.inverse() * frame.base_T_camera;
  const double brick_m = kBrick * options_.voxel_m;
  const Eigen::Matrix3f Rg = (grid_T_cam.linear() / brick_m).cast<float>();
  const Eigen::Vector3f tg = (grid_T_cam.translation() / brick_m).cast<float>();
  const float step = float(0.5 * brick_m);
  // In brick units: a pixel's footprint per metre of depth (one pixel, generous for distortion)
  // and half a voxel.
  const float footprint = float(1.0 / std::min(k.fx, k.fy) / brick_m);
  const float half_voxel = float(0.5 * options_.voxel_m / brick_m);
  const int threads = std::max(1, options_.threads);
  std::vector<std::vector<std::uint64_t>> touched(static_cast<size_t>(threads));
  std::atomic<int> next_slot{0};
  parallelFor(h, threads, [&](int row_begin, int row_end) {
    auto& keys = touched[static_cast<size_t>(next_slot.fetch_add(1))];
    // Neighbouring pixels reach the same few bricks: a small direct-mapped cache of recent keys
    // drops most repeats before they are collected.
    std::array<std::uint64_t, 256> recent;
    recent.fill(~0ull);
    for (int v = row_begin; v < row_end; ++v) {
      for (int u = 0; u < w; ++u) {
        const size_t p = static_cast<size_t>(v) * w + u;
        const float d = depth_m_[p];
        if (d <= 0.0f) continue;
        const Eigen::Vector3f ray(rays_[p].x(), rays_[p].y(), 1.0f);
        const float z0 = std::max(1e-3f, d - trunc), z1 = d + trunc;
        const int samples = 1 + int(std::ceil((z1 - z0) * ray.norm() / step));
        for (int s = 0; s <= samples; ++s) {
          const float z = z0 + (z1 - z0) * float(s) / float(samples);
          const Eigen::Vector3f g = Rg * (ray * z) + tg;
          // A voxel seen through this pixel lies up to a pixel's footprint off its central ray:
          // the bricks within that radius (plus half a voxel) of the sample are all in the band.
          const float r = z * footprint + half_voxel;
          const int i0 = std::max(0, int(std::floor(g.x() - r))),
                    i1 = std::min(nb_[0] - 1, int(std::floor(g.x() + r)));
          const int j0 = std::max(0, int(std::floor(g.y() - r))),
                    j1 = std::min(nb_[1] - 1, int(std::floor(g.y() + r)));
          const int k0 = std::max(0, int(std::floor(g.z() - r))),
                    k1 = std::min(nb_[2] - 1, int(std::floor(g.z() + r)));
          for (int bk = k0; bk <= k1; ++bk) {
            for (int bj = j0; bj <= j1; ++bj) {
              for (int bi = i0; bi <= i1; ++bi) {
                const std::uint64_t key = brickKey(bi, bj, bk);
                std::uint64_t& slot = recent[(key ^ (key >> 17) ^ (key >> 34)) & 255];
                if (slot == key) continue;
                slot = key;
                keys.push_back(key);
              }
            }
          }
        }
      }
    }
  });
  std::vector<int> update;
  {
    std::vector<std::uint64_t> all;
    size_t total = 0;
    for (const auto& t : touched) total += t.size();
    all.reserve(total);
    for (const auto& t : touched) all.insert(all.end(), t.begin(), t.end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    for (std::uint64_t key : all) {
      update.push_back(allocate(int(key & 0x1FFFF), int((key >> 17) & 0x1FFFF), int(key >> 34)));
    }
  }
  if (options_.carve_free_space) {
    // Every allocated brick may hold free space seen by this frame; the culling below skips
    // those the frame cannot see.
    update.resize(brick_coords_.size());
    for (size_t b = 0; b < update.size(); ++b) update[b] = static_cast<int>(b);
  }

  // 2. Update. grid -> camera, scaled so that voxel indices map directly.
  const Eigen::Isometry3d cam_T_grid = grid_T_cam.inverse();
  const Eigen::Matrix3f R = (cam_T_grid.linear() * options_.voxel_m).cast<float>();
  const Eigen::Vector3f t0 =
      (cam_T_grid.translation() +
       cam_T_grid.linear() * Eigen::Vector3d::Constant(0.5 * options_.voxel_m))
          .cast<float>();
  const float fx = float(k.fx), fy = float(k.fy), cx = float(k.cx), cy = float(k.cy);
  const bool distorted = k.distorted();
  const std::array<float, 5> dist = {float(k.distortion[0]), float(k.distortion[1]),
                                     float(k.distortion[2]), float(k.distortion[3]),
                                     float(k.distortion[4])};
  auto toPixel = [&](const Eigen::Vector3f& p, float& u, float& v) {
    float x = p.x() / p.z(), y = p.y() / p.z();
    if (distorted) {
      const float r2 = x * x + y * y;
      const float radial = 1.0f + r2 * (dist[0] + r2 * (dist[1] + r2 * dist[4]));
      const float xd = x * radial + 2.0f * dist[2] * x * y + dist[3] * (r2 + 2.0f * x * x);
      const float yd = y * radial + dist[2] * (r2 + 2.0f * y * y) + 2.0f * dist[3] * x * y;
      x = xd;
      y = yd;
    }
    u = fx * x + cx;
    v = fy * y + cy;
  };
  const int tile_margin = distorted ? 1 : 0;
  const bool carve = options_.carve_free_space;
  const float max_weight = options_.max_weight;
  std::atomic<std::uint64_t> updated{0};

  parallelForDynamic(static_cast<int>(update.size()), threads, 16, [&](int begin, int end) {
    std::uint64_t local_updates = 0;
    for (int n = begin; n < end; ++n) {
      const int b = update[static_cast<size_t>(n)];
      const Eigen::Vector3i& bc = brick_coords_[static_cast<size_t>(b)];
      const int ib = bc.x() * kBrick, jb = bc.y() * kBrick, kb = bc.z() * kBrick;
      // Brick bounds in the camera: depth range and pixel rectangle of its 8 corners.
      float zmin = std::numeric_limits<float>::max(), zmax = -zmin;
      float umin = zmin, umax = -zmin, vmin = zmin, vmax = -zmin;
      bool behind = false;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3f p = R * Eigen::Vector3f(float((c & 1) ? ib + kBrick - 1 : ib),
                                                      float((c & 2) ? jb + kBrick - 1 : jb),
                                                      float((c & 4) ? kb + kBrick - 1 : kb)) +
                                  t0;
        zmin = std::min(zmin, p.z());
        zmax = std::max(zmax, p.z());
        if (p.z() <= 1e-3f) {
          behind = true;
          continue;
        }
        float u = 0, v = 0;
        toPixel(p, u, v);
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
      // A brick straddling the camera plane is checked voxel by voxel over the whole image.
      if (behind) {
        if (zmax <= 1e-3f) continue;
        umin = vmin = 0;
        umax = float(w - 1);
        vmax = float(h - 1);
      }
      if (umax < 0 || vmax < 0 || umin > w - 1 || vmin > h - 1) continue;
      const int tu0 = std::max(0, int(std::floor(umin)) / kTile - tile_margin),
                tu1 = std::min(tw - 1, int(std::ceil(umax)) / kTile + tile_margin);
      const int tv0 = std::max(0, int(std::floor(vmin)) / kTile - tile_margin),
                tv1 = std::min(th - 1, int(std::ceil(vmax)) / kTile + tile_margin);
      float dmin = std::numeric_limits<float>::max(), dmax = -1.0f;
      for (int tv = tv0; tv <= tv1; ++tv) {
        for (int tu = tu0; tu <= tu1; ++tu) {
          dmin = std::min(dmin, tile_min_[static_cast<size_t>(tv) * tw + tu]);
          dmax = std::max(dmax, tile_max_[static_cast<size_t>(tv) * tw + tu]);
        }
      }
      if (dmax < 0.0f) continue;                    // no depth there
      if (dmax - zmin < -trunc) continue;           // every voxel is behind the band
      if (!carve && dmin - zmax > trunc) continue;  // every voxel in front of the band

      float* tsdf = slot(tsdf_, static_cast<size_t>(b), kBrickVoxels);
      float* weight = slot(weight_, static_cast<size_t>(b), kBrickVoxels);
      std::uint8_t* rgb_out =
          options_.integrate_color ? slot(rgb_, static_cast<size_t>(b), 3 * kBrickVoxels) : nullptr;
      const int ie = std::min(n_[0], ib + kBrick), je = std::min(n_[1], jb + kBrick),
                ke = std::min(n_[2], kb + kBrick);
      for (int kk = kb; kk < ke; ++kk) {
        for (int jj = jb; jj < je; ++jj) {
          const Eigen::Vector3f row0 = R.col(1) * float(jj) + R.col(2) * float(kk) + t0;
          const int base = ((kk - kb) * kBrick + (jj - jb)) * kBrick - ib;
          for (int ii = ib; ii < ie; ++ii) {
            const Eigen::Vector3f p = row0 + R.col(0) * float(ii);
            if (p.z() <= 1e-3f) continue;
            float uf = 0, vf = 0;
            toPixel(p, uf, vf);
            const int u = int(std::floor(uf + 0.5f)), v = int(std::floor(vf + 0.5f));
            if (u < 0 || v < 0 || u >= w || v >= h) continue;
            const float d = depth_m_[static_cast<size_t>(v) * w + u];
            if (d <= 0.0f) continue;
            const float sdf = d - p.z();
            if (sdf < -trunc) continue;
            const bool in_band = sdf <= trunc;
            if (!in_band && !carve) continue;
            const int idx = base + ii;
            const float wv = weight[idx];
            const float value = in_band ? sdf * inv_trunc : 1.0f;
            tsdf[idx] = (tsdf[idx] * wv + value) / (wv + 1.0f);
            weight[idx] = std::min(max_weight, wv + 1.0f);
            if (fuse_color && in_band) {
              const cv::Vec3b c = rgb.at<cv::Vec3b>(v, u);
              std::uint8_t* o = rgb_out + 3 * idx;
              for (int ch = 0; ch < 3; ++ch) {
                o[ch] = static_cast<std::uint8_t>(std::lround((o[ch] * wv + c[ch]) / (wv + 1.0f)));
              }
            }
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
