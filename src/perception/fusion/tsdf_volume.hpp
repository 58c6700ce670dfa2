#pragma once
// Sparse truncated signed distance volume over an oriented box (the ROI), integrated from depth
// frames with known poses by projecting voxels into each frame.
//
// Storage: 8^3-voxel bricks, allocated on demand where a frame's truncation band (each valid
// depth pixel's ray from d - truncation to d + truncation) falls inside the ROI, found by a
// brick-coordinate hash. Only memory limits the ROI (each axis up to 2^20 voxels); a 2.5 m room
// at 4 mm is ~1e5 bricks (see memoryBytes()). Unobserved space costs nothing.
//
// Update per frame: the bricks the band touches (and, with carve_free_space, every allocated
// brick in the view in front of the measured surface). A voxel at projective distance
// sdf = d - z updates as tsdf = min(1, sdf / truncation) when sdf >= -truncation; without
// carving, voxels with sdf > truncation are left alone (the classic band-only update), with
// carving they are observed as free (+1), which removes surfaces that other views saw wrongly
// (grazing views, flying pixels) the way Open3D's integration does inside its blocks.
// Depth outside [min_depth_m, max_depth_m] is ignored (the cut-off). With integrate_color and a
// frame that carries colour (BGR, BGRA or grey, registered to depth), voxels in the band also
// average the colour seen (RGB).
// Not for the RT path (allocates; threads).
#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "perception/core/camera_intrinsics.hpp"
#include "perception/core/rgbd_frame.hpp"

namespace ius::perception {

struct TsdfRoi {
  Eigen::Isometry3d base_T_grid = Eigen::Isometry3d::Identity();  // grid origin = box corner
  Eigen::Vector3d size_m = Eigen::Vector3d::Constant(0.1);
};

struct TsdfOptions {
  double voxel_m = 0.001;
  double truncation_m = 0.004;
  int threads = 2;
  float max_weight = 1000.0f;
  bool carve_free_space = false;  // on for the phantom procedure (SimScanOptions)
  double min_depth_m = 0.0;       // depth cut-off: only depths in [min, max] are fused
  double max_depth_m = 0.0;       // 0 = no upper cut-off
  bool integrate_color = false;   // keep per-voxel colour when the frames carry it
};

class TsdfVolume {
 public:
  static constexpr int kBrick = 8;
  static constexpr int kBrickVoxels = kBrick * kBrick * kBrick;
  static constexpr int kMaxVoxelsPerAxis = 1 << 20;

  // Throws std::invalid_argument naming the field for a non-positive voxel, a truncation not
  // above the voxel, a bad cut-off, or a ROI axis outside 2..2^20 voxels.
  TsdfVolume(const TsdfRoi& roi, const TsdfOptions& options);

  // Throws std::invalid_argument if the depth is not CV_16UC1 of the intrinsics' size, or the
  // colour (when fused) is not CV_8UC1/3/4 of that size.
  void integrate(const RgbdFrame& frame, const CameraIntrinsics& intrinsics);

  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  double voxel() const { return options_.voxel_m; }
  const TsdfOptions& options() const { return options_; }
  const TsdfRoi& roi() const { return roi_; }
  // Random access (a hash look-up): unallocated voxels read tsdf 1, weight 0.
  float tsdf(int i, int j, int k) const;
  float weight(int i, int j, int k) const;
  // RGB of a voxel (0 0 0 if unobserved or no colour was fused).
  std::array<std::uint8_t, 3> color(int i, int j, int k) const;
  bool hasColor() const { return options_.integrate_color && colored_; }
  // Voxel centre in the base frame.
  Eigen::Vector3d voxelCentre(double i, double j, double k) const {
    return roi_.base_T_grid * (Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5) * options_.voxel_m);
  }
  std::uint64_t updatedVoxels() const { return updated_; }

  // Bricks: allocated count, their brick coordinates (voxel origin / kBrick), and their data
  // (kBrickVoxels values, x fastest). findBrick returns -1 for an unallocated brick.
  std::size_t brickCount() const { return brick_coords_.size(); }
  const Eigen::Vector3i& brickCoord(std::size_t b) const { return brick_coords_[b]; }
  int findBrick(int bi, int bj, int bk) const;
  const float* brickTsdf(std::size_t b) const { return slot(tsdf_, b, kBrickVoxels); }
  const float* brickWeight(std::size_t b) const { return slot(weight_, b, kBrickVoxels); }
  // Bytes held by the voxel data, the colour and the brick index (the volume's memory).
  std::size_t memoryBytes() const;

 private:
  static std::uint64_t brickKey(int bi, int bj, int bk) {
    return (static_cast<std::uint64_t>(bk) << 34) | (static_cast<std::uint64_t>(bj) << 17) |
           static_cast<std::uint64_t>(bi);
  }
  int allocate(int bi, int bj, int bk);
  int voxelBrick(int i, int j, int k, int& offset) const;

  TsdfRoi roi_;
  TsdfOptions options_;
  int n_[3] = {0, 0, 0};
  int nb_[3] = {0, 0, 0};  // bricks per axis
  std::unordered_map<std::uint64_t, int> brick_index_;
  std::vector<Eigen::Vector3i> brick_coords_;
  // Brick data in fixed chunks of kChunkBricks bricks: growing never copies or over-allocates
  // by more than one chunk.
  static constexpr std::size_t kChunkBricks = 256;
  template <typename T>
  static T* slot(const std::vector<std::unique_ptr<T[]>>& chunks, std::size_t b, std::size_t per) {
    return chunks[b / kChunkBricks].get() + (b % kChunkBricks) * per;
  }
  std::vector<std::unique_ptr<float[]>> tsdf_;
  std::vector<std::unique_ptr<float[]>> weight_;
  std::vector<std::unique_ptr<std::uint8_t[]>> rgb_;  // 3 per voxel, only with integrate_color
  bool colored_ = false;                              // a frame with colour was fused
  // Scratch, reused across frames.
  std::vector<float> depth_m_;
  std::vector<float> tile_min_, tile_max_;
  std::vector<Eigen::Vector2f> rays_;  // undistorted normalised ray of each pixel
  CameraIntrinsics rays_for_;
  std::uint64_t updated_ = 0;
};

}  // namespace ius::perception
