#pragma once
// One B-mode image and where it was taken: the type the simulator, the frame grabber, the
// recorder and the compounder share.
//
// Image frame (PLUS "MF" orientation): column u runs along the probe's aperture (element
// direction, +x of the image frame), row v runs away from the probe face into the tissue (+y).
// Pixel (u, v) has its centre at image coordinates (u * spacing_x_m, v * spacing_y_m, 0) in
// metres; image_T_probe (the probe calibration) and base_T_probe (FK at the frame's time) carry
// it to the robot base: base_T_image = base_T_probe * probe_T_image.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace ius::ultrasound {

struct UsImage {
  int width = 0;   // columns (scan lines, or resampled lateral pixels)
  int height = 0;  // rows (depth samples)
  double spacing_x_m = 0.0;  // lateral pixel pitch
  double spacing_y_m = 0.0;  // axial pixel pitch
  std::vector<std::uint8_t> pixels;  // row-major, width * height, 8-bit brightness

  std::uint8_t at(int u, int v) const { return pixels[static_cast<std::size_t>(v) * width + u]; }
};

// A tracked frame: the image, its acquisition time and the image-to-base transform.
struct TrackedUsFrame {
  UsImage image;
  double timestamp_s = 0.0;
  Eigen::Isometry3d base_T_image = Eigen::Isometry3d::Identity();
  bool pose_valid = true;  // false: the pose was not known at the frame's time (ImageStatus != OK)
};

}  // namespace ius::ultrasound
