#include "bench/perception/open3d_tsdf_peers.hpp"

#include <omp.h>
#include <tbb/global_control.h>

#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/core/Tensor.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>
#include <open3d/t/geometry/Image.h>
#include <open3d/t/geometry/TriangleMesh.h>
#include <open3d/t/geometry/VoxelBlockGrid.h>
#include <chrono>
#include <cmath>

namespace ius::bench::peers {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void copyMesh(const open3d::geometry::TriangleMesh& mesh, Open3dTsdfResult& result) {
  result.vertices = mesh.vertices_;
  result.triangles = mesh.triangles_;
}

Open3dTsdfResult runLegacy(open3d::pipelines::integration::TSDFVolume& volume,
                           const Open3dTsdfSetup& setup,
                           const std::vector<Open3dDepthFrame>& frames) {
  const open3d::camera::PinholeCameraIntrinsic intrinsic(setup.width, setup.height, setup.fx,
                                                         setup.fy, setup.cx, setup.cy);
  // The legacy volumes take RGB-D images; colour is ignored (NoColor), so a blank one is given.
  open3d::geometry::Image blank;
  blank.Prepare(setup.width, setup.height, 3, 1);
  std::vector<std::shared_ptr<open3d::geometry::RGBDImage>> images;
  for (const auto& frame : frames) {
    images.push_back(open3d::geometry::RGBDImage::CreateFromColorAndDepth(
        blank, *frame.depth, setup.depth_scale, setup.depth_max_m, false));
  }
  Open3dTsdfResult result;
  const auto start = Clock::now();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    volume.Integrate(*images[i], intrinsic, frames[i].extrinsic);
  }
  result.ms_per_frame = msSince(start) / static_cast<double>(frames.size());
  copyMesh(*volume.ExtractTriangleMesh(), result);
  return result;
}

Open3dTsdfResult runVoxelBlockGrid(const Open3dTsdfSetup& setup,
                                   const std::vector<Open3dDepthFrame>& frames) {
  namespace core = open3d::core;
  const core::Device cpu("CPU:0");
  const float multiplier = static_cast<float>(setup.truncation_m / setup.voxel_m);
  open3d::t::geometry::VoxelBlockGrid grid({"tsdf", "weight"}, {core::Float32, core::Float32},
                                           {{1}, {1}}, static_cast<float>(setup.voxel_m), 16, 50000,
                                           cpu);
  const core::Tensor intrinsic(
      std::vector<double>{setup.fx, 0, setup.cx, 0, setup.fy, setup.cy, 0, 0, 1}, {3, 3},
      core::Float64);
  std::vector<open3d::t::geometry::Image> depths;
  std::vector<core::Tensor> extrinsics;
  for (const auto& frame : frames) {
    depths.push_back(open3d::t::geometry::Image::FromLegacy(*frame.depth, cpu));
    Eigen::Matrix<double, 4, 4, Eigen::RowMajor> row_major = frame.extrinsic;
    extrinsics.emplace_back(std::vector<double>(row_major.data(), row_major.data() + 16),
                            core::SizeVector{4, 4}, core::Float64);
  }
  Open3dTsdfResult result;
  const auto start = Clock::now();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const core::Tensor blocks = grid.GetUniqueBlockCoordinates(
        depths[i], intrinsic, extrinsics[i], static_cast<float>(setup.depth_scale),
        static_cast<float>(setup.depth_max_m), multiplier);
    grid.Integrate(blocks, depths[i], intrinsic, extrinsics[i],
                   static_cast<float>(setup.depth_scale), static_cast<float>(setup.depth_max_m),
                   multiplier);
  }
  result.ms_per_frame = msSince(start) / static_cast<double>(frames.size());
  // Weight threshold 1: a voxel seen once counts, as in the legacy volumes.
  copyMesh(grid.ExtractTriangleMesh(1.0f).ToLegacy(), result);
  return result;
}

}  // namespace

const char* integratorName(Open3dIntegrator integrator) {
  switch (integrator) {
    case Open3dIntegrator::kUniform:
      return "uniform";
    case Open3dIntegrator::kScalable:
      return "scalable";
    case Open3dIntegrator::kVoxelBlockGrid:
      return "vbg";
  }
  return "?";
}

Open3dTsdfResult runOpen3dTsdf(Open3dIntegrator integrator, const Open3dTsdfSetup& setup,
                               const std::vector<Open3dDepthFrame>& frames, int threads) {
  omp_set_num_threads(threads);
  const tbb::global_control tbb_threads(tbb::global_control::max_allowed_parallelism,
                                        static_cast<std::size_t>(threads));
  using namespace open3d::pipelines::integration;
  switch (integrator) {
    case Open3dIntegrator::kUniform: {
      const int resolution = static_cast<int>(std::lround(setup.uniform_length_m / setup.voxel_m));
      UniformTSDFVolume volume(setup.uniform_length_m, resolution, setup.truncation_m,
                               TSDFVolumeColorType::NoColor);
      return runLegacy(volume, setup, frames);
    }
    case Open3dIntegrator::kScalable: {
      ScalableTSDFVolume volume(setup.voxel_m, setup.truncation_m, TSDFVolumeColorType::NoColor);
      return runLegacy(volume, setup, frames);
    }
    case Open3dIntegrator::kVoxelBlockGrid:
      return runVoxelBlockGrid(setup, frames);
  }
  return {};
}

}  // namespace ius::bench::peers
