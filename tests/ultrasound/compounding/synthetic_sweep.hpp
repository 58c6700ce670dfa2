#pragma once
// Test support: a tiny analytic phantom and slicer, standing in for the B-mode simulator.
// Spheres (known centres and radii), bright ones like olives and a dark one like a grape, in a
// mid-grey background, all with multiplicative
// Rayleigh "speckle" fixed in the base frame (one sample per 0.2 mm cell, seeded by the cell),
// so the same tissue gives the same pattern in every frame. A frame is rendered by slicing the
// phantom at each pixel centre of the image plane; the sweep is recorded through the
// TrackedRecorder from 1 kHz probe poses, as on the robot.
#include <cmath>
#include <cstdint>
#include <vector>

#include "ultrasound/recording/probe_calibration.hpp"
#include "ultrasound/recording/tracked_recorder.hpp"

namespace ius::ultrasound::test {

struct Sphere {
  Eigen::Vector3d centre_m;
  double radius_m;
  double mean = 170.0;  // mean intensity inside (the background's is 60)
};

struct SpherePhantom {
  std::vector<Sphere> spheres;
  double background_mean = 60.0;
  double speckle_cell_m = 0.2e-3;

  // The ground-truth callback of evaluateInclusions.
  int inclusionAt(const Eigen::Vector3d& p) const {
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      if ((p - spheres[i].centre_m).squaredNorm() <= spheres[i].radius_m * spheres[i].radius_m) {
        return static_cast<int>(i);
      }
    }
    return -1;
  }

  // Rayleigh with mean 1, from a hash of the speckle cell.
  double speckle(const Eigen::Vector3d& p) const {
    const auto cell = [&](double x) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / speckle_cell_m)));
    };
    std::uint64_t h = cell(p.x()) * 0x9E3779B97F4A7C15ull ^ cell(p.y()) * 0xC2B2AE3D27D4EB4Full ^
                      cell(p.z()) * 0x165667B19E3779F9ull;
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    const double uniform = (static_cast<double>(h >> 11) + 0.5) / 9007199254740992.0;
    return std::sqrt(-2.0 * std::log(uniform)) / 1.2533141373155;
  }

  std::uint8_t intensity(const Eigen::Vector3d& p) const {
    const int inclusion = inclusionAt(p);
    const double mean = inclusion >= 0 ? spheres[inclusion].mean : background_mean;
    return static_cast<std::uint8_t>(std::clamp(mean * speckle(p), 0.0, 255.0));
  }
};

inline UsImage sliceImage(const SpherePhantom& phantom, const Eigen::Isometry3d& base_T_image,
                          int width, int height, double spacing_x_m, double spacing_y_m) {
  UsImage image;
  image.width = width;
  image.height = height;
  image.spacing_x_m = spacing_x_m;
  image.spacing_y_m = spacing_y_m;
  image.pixels.resize(static_cast<std::size_t>(width) * height);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      image.pixels[static_cast<std::size_t>(v) * width + u] =
          phantom.intensity(base_T_image * Eigen::Vector3d(u * spacing_x_m, v * spacing_y_m, 0));
    }
  }
  return image;
}

// Four bright inclusions of 8-12 mm and a dark one of 9 mm below a face at z = 0.1 m, and a
// bright one of 3 mm (below the size the issue scores).
inline SpherePhantom spherePhantom() {
  SpherePhantom phantom;
  const double face = 0.1;
  phantom.spheres = {
      {{-0.008, -0.006, face - 0.015}, 0.005}, {{0.009, 0.004, face - 0.025}, 0.0045},
      {{-0.002, 0.007, face - 0.038}, 0.006},  {{0.011, -0.008, face - 0.040}, 0.0043},
      {{0.000, -0.002, face - 0.022}, 0.0015}, {{0.010, -0.006, face - 0.013}, 0.0045, 10.0}};
  return phantom;
}

struct SweepSpec {
  int width = 256;
  int height = 512;
  double aperture_m = 0.038;
  double depth_m = 0.050;
  double length_m = 0.032;  // along base y
  double speed_m_s = 0.010;
  double frame_rate_hz = 40.0;
  double tilt_amplitude_rad = 0.08;  // rocking about the probe's array axis
};

// The probe face at z = 0.1 looking down (tcp z = -base z, tcp x = base x), moving along +y
// and rocking about its array axis.
inline Eigen::Isometry3d probePose(const SweepSpec& spec, double t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      Eigen::AngleAxisd(spec.tilt_amplitude_rad * std::sin(2.0 * t), Eigen::Vector3d::UnitX())
          .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.0, -0.5 * spec.length_m + spec.speed_m_s * t, 0.1);
  return pose;
}

// Records the sweep: robot poses at 1 kHz, frames at frame_rate_hz rendered at their true pose;
// the frames' base_T_image come from the recorder's interpolation.
inline std::vector<RecordedFrame> recordSweep(const SpherePhantom& phantom, const SweepSpec& spec) {
  const double sx = spec.aperture_m / spec.width, sy = spec.depth_m / spec.height;
  const Eigen::Isometry3d probe_T_image = defaultProbeTImage(spec.width, sx);
  TrackedRecorder recorder(probe_T_image);
  const double duration = spec.length_m / spec.speed_m_s;
  double next_frame = 0.5e-3;
  for (int tick = 0; tick * 1e-3 <= duration; ++tick) {
    const double t = tick * 1e-3;
    while (next_frame < t) {
      const Eigen::Isometry3d base_T_image = probePose(spec, next_frame) * probe_T_image;
      recorder.addFrame(sliceImage(phantom, base_T_image, spec.width, spec.height, sx, sy),
                        next_frame, {}, {});
      next_frame += 1.0 / spec.frame_rate_hz;
    }
    recorder.addProbePose(t, probePose(spec, t));
  }
  return recorder.finish();
}

inline std::vector<TrackedUsFrame> trackedFrames(const std::vector<RecordedFrame>& recorded) {
  std::vector<TrackedUsFrame> frames;
  for (const RecordedFrame& r : recorded) frames.push_back(r.frame);
  return frames;
}

}  // namespace ius::ultrasound::test
