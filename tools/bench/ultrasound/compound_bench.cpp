// 3D compounding speed: frames of the board's image size (ultrasound.display; 256 x 512 when
// the board has no ultrasound section) splatted into a 0.3 mm grid over the sweep's bounding
// box, PLUS's default linear splatting with mean compounding (us_compound_frames_per_s), and
// nearest-neighbour beside it. Frames: fixed Rayleigh-like speckle, a 0.25 mm-step sweep with
// a rocking tilt, so the image planes cut the grid obliquely. Hole filling is timed apart (it
// runs once per volume, not per frame).
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "bench/bench_registry.hpp"
#include "ultrasound/compounding/volume_compounder.hpp"

namespace {

using namespace ius::ultrasound;
using Clock = std::chrono::steady_clock;

std::vector<TrackedUsFrame> benchSweep(int width, int height, double aperture_m, double depth_m,
                                       int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(1e-6, 1.0);
  std::vector<TrackedUsFrame> frames(count);
  for (int n = 0; n < count; ++n) {
    TrackedUsFrame& frame = frames[n];
    frame.image.width = width;
    frame.image.height = height;
    frame.image.spacing_x_m = aperture_m / width;
    frame.image.spacing_y_m = depth_m / height;
    frame.image.pixels.resize(static_cast<std::size_t>(width) * height);
    for (auto& p : frame.image.pixels) {
      p = static_cast<std::uint8_t>(
          std::min(255.0, 48.0 * std::sqrt(-2.0 * std::log(uniform(rng)))));
    }
    Eigen::Isometry3d base_T_image = Eigen::Isometry3d::Identity();
    base_T_image.linear() = (Eigen::AngleAxisd(0.1 * std::sin(0.05 * n), Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
    base_T_image.translation() = Eigen::Vector3d(0.4 - 0.5 * aperture_m, -0.02 + 2.5e-4 * n, 0.1);
    frame.base_T_image = base_T_image;
  }
  return frames;
}

double framesPerSecond(const VolumeGrid& grid, const std::vector<TrackedUsFrame>& frames,
                       Interpolation interpolation) {
  VolumeCompounder compounder(grid, {interpolation, Compounding::kMean});
  std::vector<double> rates;
  for (int repeat = 0; repeat < 3; ++repeat) {
    compounder.clear();
    const auto start = Clock::now();
    std::size_t landed = 0;
    for (const TrackedUsFrame& frame : frames) landed += compounder.insert(frame);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    ius::bench::doNotOptimize(landed);
    rates.push_back(frames.size() / seconds);
  }
  return ius::bench::median(rates);
}

}  // namespace

IUS_BENCH(us_compound) {
  int width = 256, height = 512;
  double aperture_m = 0.038, depth_m = 0.05;
  if (context.board.ultrasound) {
    width = context.board.ultrasound->display.width;
    height = context.board.ultrasound->display.height;
    aperture_m = context.board.ultrasound->probe.aperture_m;
    depth_m = context.board.ultrasound->probe.depth_m;
  }
  const std::vector<TrackedUsFrame> frames = benchSweep(width, height, aperture_m, depth_m, 160);
  const VolumeGrid grid = gridFromSweep(frames, 0.3e-3, 1e-3);
  ius::bench::report("us_compound_frames_per_s",
                     framesPerSecond(grid, frames, Interpolation::kLinear), "frames/s");
  ius::bench::report("us_compound_nn_frames_per_s",
                     framesPerSecond(grid, frames, Interpolation::kNearestNeighbour), "frames/s");
  VolumeCompounder compounder(grid, {});
  for (const TrackedUsFrame& frame : frames) compounder.insert(frame);
  const auto start = Clock::now();
  const CompoundedVolume volume = compounder.finish();
  ius::bench::doNotOptimize(volume.values.data());
  ius::bench::report("us_compound_finish_ms",
                     std::chrono::duration<double, std::milli>(Clock::now() - start).count(), "ms");
}
