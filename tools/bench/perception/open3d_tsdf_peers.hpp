#pragma once
// The TSDF fusion peers (issue 15 item 3): Open3D 0.16's UniformTSDFVolume, ScalableTSDFVolume
// and tensor VoxelBlockGrid on the CPU, fed the same depth frames, voxel, truncation and depth
// range as ours. Open3D takes no ROI, so the caller blanks the depth outside the ROI before the
// frames are handed over (untimed): every integrator sees the same surface.
//
// Thread count: Open3D parallelises with OpenMP (legacy volumes, tensor kernels) and TBB (the
// tensor hash map). Both are capped at `threads` for the run (omp_set_num_threads and
// tbb::global_control); OMP_WAIT_POLICY=passive must be in the environment before the process
// starts (libgomp reads it at load), which ius-bench ensures, so spinning OpenMP workers do not
// decide the figure on a loaded machine.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include <open3d/geometry/Image.h>

namespace ius::bench::peers {

struct Open3dDepthFrame {
  std::shared_ptr<open3d::geometry::Image> depth;  // 1 channel, 2 bytes (uint16)
  Eigen::Matrix4d extrinsic;                       // peer world -> camera
};

struct Open3dTsdfSetup {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double depth_scale = 1000.0;  // depth units per metre
  double depth_max_m = 3.0;
  double voxel_m = 0.001;
  double truncation_m = 0.004;
  // The uniform volume is a cube at the world origin with this edge (the ROI, in the world the
  // extrinsics map from); the sparse ones need no extent.
  double uniform_length_m = 0.0;
};

enum class Open3dIntegrator { kUniform, kScalable, kVoxelBlockGrid };
const char* integratorName(Open3dIntegrator integrator);  // uniform, scalable, vbg

struct Open3dTsdfResult {
  double ms_per_frame = 0.0;
  std::vector<Eigen::Vector3d> vertices;  // in the peer world frame
  std::vector<Eigen::Vector3i> triangles;
};

Open3dTsdfResult runOpen3dTsdf(Open3dIntegrator integrator, const Open3dTsdfSetup& setup,
                               const std::vector<Open3dDepthFrame>& frames, int threads);

}  // namespace ius::bench::peers
