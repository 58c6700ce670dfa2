#pragma once
// Truncated signed distance volume over an oriented box (the ROI), integrated from depth frames
// with known poses by projecting voxels into each frame. Voxels are processed in 8^3 bricks; a
// brick whose depth range (from a per-tile min/max of the frame) cannot come within the truncation
// band is skipped, which is where most of the speed comes from: only the band around the observed
// surface is updated (free space beyond the band is not carved, as in hashed TSDFs).
#include <cstdint>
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
};

class TsdfVolume {
 public:
  static constexpr int kBrick = 8;

  // Throws std::invalid_argument for a non-positive voxel or truncation, or a ROI over 512^3.
  TsdfVolume(const TsdfRoi& roi, const TsdfOptions& options);

  void integrate(const RgbdFrame& frame, const CameraIntrinsics& intrinsics);

  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  double voxel() const { return options_.voxel_m; }
  const TsdfRoi& roi() const { return roi_; }
  size_t index(int i, int j, int k) const {
    return (static_cast<size_t>(k) * n_[1] + j) * n_[0] + i;
  }
  float tsdf(int i, int j, int k) const { return tsdf_[index(i, j, k)]; }
  float weight(int i, int j, int k) const { return weight_[index(i, j, k)]; }
  // Voxel centre in the base frame.
  Eigen::Vector3d voxelCentre(double i, double j, double k) const {
    return roi_.base_T_grid * (Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5) * options_.voxel_m);
  }
  std::uint64_t updatedVoxels() const { return updated_; }

 private:
  TsdfRoi roi_;
  TsdfOptions options_;
  int n_[3] = {0, 0, 0};
  std::vector<float> tsdf_;
  std::vector<float> weight_;
  std::vector<float> depth_m_;  // scratch: the frame in metres
  std::vector<float> tile_min_, tile_max_;
  std::uint64_t updated_ = 0;
};

}  // namespace ius::perception
