#pragma once
// A small recorded sweep with varied content for the sequence-file tests: distinct pixels per
// frame, awkward doubles (to catch lossy printing), one INVALID frame.
#include <cmath>
#include <vector>

#include "ultrasound/recording/tracked_recorder.hpp"

namespace ius::ultrasound::test {

inline std::vector<RecordedFrame> sampleSweep(int width = 37, int height = 23, int count = 5) {
  std::vector<RecordedFrame> frames(count);
  for (int n = 0; n < count; ++n) {
    RecordedFrame& recorded = frames[n];
    UsImage& image = recorded.frame.image;
    image.width = width;
    image.height = height;
    image.spacing_x_m = 0.1484375e-3;
    image.spacing_y_m = 0.09765625e-3 * (1.0 + 1e-9);
    image.pixels.resize(static_cast<std::size_t>(width) * height);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        image.pixels[static_cast<std::size_t>(v) * width + u] =
            static_cast<std::uint8_t>((u * 7 + v * 13 + n * 31) % 256);
      }
    }
    recorded.frame.timestamp_s = 1234.5678901234567 + n / 30.0;
    recorded.frame.pose_valid = n != 2;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() =
        Eigen::AngleAxisd(0.3 + 0.1 * n, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(0.4 + n * 1e-4 / 3.0, -0.1 / 7.0, 0.2 + std::sqrt(2e-6));
    recorded.frame.base_T_image = recorded.frame.pose_valid ? pose : Eigen::Isometry3d::Identity();
    recorded.wrench = {0.1 * n, -1.0 / 3.0, 5.25, 1e-3 / 7.0, 0.0, -0.02};
    recorded.rho = {0.01 * n, -0.015, 0.0021 / 3.0, 0.7};
  }
  return frames;
}

}  // namespace ius::ultrasound::test
