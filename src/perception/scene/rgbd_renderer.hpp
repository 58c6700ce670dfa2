#pragma once
// Ray-casting RGB-D camera over the simulated scene, with a D435-like depth noise model.
// Everything random comes from the seed passed to render(), so frames are reproducible.
#include <cstdint>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "perception/core/camera_intrinsics.hpp"
#include "perception/scene/sim_scene.hpp"

namespace ius::perception {

struct DepthNoiseModel {
  bool enabled = true;
  // RMS = z^2 * subpixel / (fx * baseline) (stereo disparity error; D435: 0.08 px, 50 mm).
  double subpixel_px = 0.08;
  double baseline_m = 0.050;
  double depth_unit_m = 0.001;  // quantisation step
  double min_range_m = 0.1;
  double max_range_m = 2.0;
  // No depth where the ray meets the surface flatter than this (stereo matching fails there).
  double grazing_limit_deg = 78.0;
  // Pixels next to a depth jump larger than this lose depth with edge_hole_probability.
  double edge_jump_m = 0.008;
  double edge_hole_probability = 0.6;
  double dropout_probability = 0.002;  // isolated missing pixels
};

struct RenderOptions {
  int threads = 2;
  int marker_supersampling = 4;    // n x n samples on marker pixels (anti-aliased edges)
  double color_noise_sigma = 1.5;  // 8-bit levels
};

struct RenderedFrame {
  cv::Mat color;       // CV_8UC3 BGR
  cv::Mat depth;       // CV_16UC1 in noise.depth_unit_m
  cv::Mat true_depth;  // CV_32F metres (0 = miss), before noise
};

class RgbdRenderer {
 public:
  RgbdRenderer(const SimScene& scene, CameraIntrinsics intrinsics, DepthNoiseModel noise,
               RenderOptions options = {});

  // Renders from the true camera pose (base <- camera, optical frame).
  RenderedFrame render(const Eigen::Isometry3d& base_T_camera, std::uint64_t seed) const;

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  double depthRms(double z) const;

 private:
  const SimScene& scene_;
  CameraIntrinsics intrinsics_;
  DepthNoiseModel noise_;
  RenderOptions options_;
};

// Noise model with the board's units, ranges and intrinsics.
DepthNoiseModel noiseFromBoard(const board::Camera& camera);

}  // namespace ius::perception
