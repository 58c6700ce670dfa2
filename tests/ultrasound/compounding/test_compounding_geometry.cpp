// Compounding geometry against hand-computed voxels: a single frame at a known pose lands in
// the right voxels (nearest-neighbour and linear weights), the compounding modes combine as
// defined, hole filling closes a gap without growing the region, and the inclusion scores match
// a case whose Dice and centroid error are known exactly.
#include <catch2/catch.hpp>

#include "ultrasound/compounding/inclusion_metrics.hpp"
#include "ultrasound/compounding/volume_compounder.hpp"

using namespace ius::ultrasound;

namespace {

constexpr double kMm = 1e-3;

VolumeGrid millimetreGrid(int n = 20) {
  VolumeGrid grid;
  grid.origin_m = Eigen::Vector3d::Zero();
  grid.spacing_m = kMm;
  grid.size = Eigen::Vector3i(n, n, n);
  return grid;
}

// 5 x 4 pixels at 1 mm, value 10 u + v + 1 (all distinct). Image x -> base +y, image y ->
// base -z (depth downward), image z -> base -x; pixel (0, 0) at `origin`.
TrackedUsFrame knownFrame(const Eigen::Vector3d& origin_mm, std::uint8_t offset = 0) {
  TrackedUsFrame frame;
  frame.image.width = 5;
  frame.image.height = 4;
  frame.image.spacing_x_m = kMm;
  frame.image.spacing_y_m = kMm;
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 5; ++u) frame.image.pixels.push_back(10 * u + v + 1 + offset);
  }
  frame.base_T_image.linear().col(0) = Eigen::Vector3d::UnitY();
  frame.base_T_image.linear().col(1) = -Eigen::Vector3d::UnitZ();
  frame.base_T_image.linear().col(2) = -Eigen::Vector3d::UnitX();
  frame.base_T_image.translation() = origin_mm * kMm;
  return frame;
}

std::size_t observedCount(const CompoundedVolume& volume) {
  std::size_t n = 0;
  for (VoxelState s : volume.state) n += s == VoxelState::kObserved;
  return n;
}

}  // namespace

TEST_CASE("A single frame at a known pose lands in the hand-computed voxels") {
  for (const double offset_mm : {0.0, 0.4, -0.45}) {  // within half a voxel: same voxels
    VolumeCompounder compounder(millimetreGrid(),
                                {Interpolation::kNearestNeighbour, Compounding::kMean});
    REQUIRE(compounder.insert(knownFrame({5 + offset_mm, 3 - offset_mm, 15 + offset_mm})) == 20);
    const CompoundedVolume volume = compounder.finish({{}, 0.5});
    REQUIRE(observedCount(volume) == 20);
    for (int v = 0; v < 4; ++v) {
      for (int u = 0; u < 5; ++u) {
        // Pixel (u, v) is at base (5, 3 + u, 15 - v) mm.
        const std::size_t index = volume.grid.index(5, 3 + u, 15 - v);
        REQUIRE(volume.state[index] == VoxelState::kObserved);
        REQUIRE(volume.values[index] == 10 * u + v + 1);
      }
    }
  }
  // Past half a voxel the frame moves to the next voxel.
  VolumeCompounder compounder(millimetreGrid(),
                              {Interpolation::kNearestNeighbour, Compounding::kMean});
  compounder.insert(knownFrame({5.6, 3, 15}));
  const CompoundedVolume volume = compounder.finish({{}, 0.5});
  REQUIRE(volume.values[volume.grid.index(6, 3, 15)] == 1);
  REQUIRE(volume.state[volume.grid.index(5, 3, 15)] == VoxelState::kEmpty);
}

TEST_CASE("Linear splatting spreads a pixel over its neighbours by trilinear weight") {
  // On voxel centres: each pixel goes to one voxel only.
  VolumeCompounder on_centres(millimetreGrid(), {Interpolation::kLinear, Compounding::kMean});
  on_centres.insert(knownFrame({5, 3, 15}));
  REQUIRE(observedCount(on_centres.finish({{}, 0.5})) == 20);
  // A quarter voxel along x: voxels x = 5 and x = 6 both hold the pixel's value (one frame).
  VolumeCompounder shifted(millimetreGrid(), {Interpolation::kLinear, Compounding::kMean});
  shifted.insert(knownFrame({5.25, 3, 15}));
  const CompoundedVolume volume = shifted.finish({{}, 0.5});
  REQUIRE(observedCount(volume) == 40);
  REQUIRE(volume.values[volume.grid.index(5, 4, 14)] == 12);
  REQUIRE(volume.values[volume.grid.index(6, 4, 14)] == 12);
  // Two frames of different value, a quarter voxel either side of x = 6: voxel 6 holds the
  // weighted mean 0.75 a + 0.25 b over weights 0.75 + 0.75 -> (a + b) / 2 here by symmetry,
  // while voxel 5 only sees the first frame.
  VolumeCompounder pair(millimetreGrid(), {Interpolation::kLinear, Compounding::kMean});
  pair.insert(knownFrame({5.75, 3, 15}, 0));
  pair.insert(knownFrame({6.25, 3, 15}, 100));
  const CompoundedVolume both = pair.finish({{}, 0.5});
  REQUIRE(both.values[both.grid.index(6, 3, 15)] == 51);  // (1 + 101) / 2
  REQUIRE(both.values[both.grid.index(5, 3, 15)] == 1);
  REQUIRE(both.values[both.grid.index(7, 3, 15)] == 101);
}

TEST_CASE("Mean maximum and latest compounding combine two frames as defined") {
  const auto compound = [](Compounding mode, std::uint8_t first, std::uint8_t second) {
    VolumeCompounder compounder(millimetreGrid(), {Interpolation::kNearestNeighbour, mode});
    compounder.insert(knownFrame({5, 3, 15}, first));
    compounder.insert(knownFrame({5, 3, 15}, second));
    const CompoundedVolume volume = compounder.finish({{}, 0.5});
    return volume.values[volume.grid.index(5, 3, 15)];  // pixel (0, 0): 1 + offset
  };
  REQUIRE(compound(Compounding::kMean, 99, 199) == 150);
  REQUIRE(compound(Compounding::kMaximum, 199, 99) == 200);
  REQUIRE(compound(Compounding::kMaximum, 99, 199) == 200);
  REQUIRE(compound(Compounding::kLatest, 199, 99) == 100);
  REQUIRE(compound(Compounding::kLatest, 99, 199) == 200);
}

TEST_CASE("Frames without a valid pose are not compounded") {
  VolumeCompounder compounder(millimetreGrid(), {});
  TrackedUsFrame frame = knownFrame({5, 3, 15});
  frame.pose_valid = false;
  REQUIRE(compounder.insert(frame) == 0);
  REQUIRE(observedCount(compounder.finish()) == 0);
}

TEST_CASE("Hole filling closes a missing slice without growing the swept region") {
  // Frames every voxel along x from 2 to 17, but none at x = 10.
  VolumeCompounder compounder(millimetreGrid(),
                              {Interpolation::kNearestNeighbour, Compounding::kMean});
  for (int x = 2; x <= 17; ++x) {
    if (x != 10) compounder.insert(knownFrame({double(x), 3, 15}, x == 9 ? 0 : 20));
  }
  const CompoundedVolume raw = compounder.finish({{}, 0.5});
  REQUIRE(raw.state[raw.grid.index(10, 5, 13)] == VoxelState::kEmpty);
  // Inside the image (the hole's voxels off the image border) a 3 x 3 x 3 kernel fills it.
  const CompoundedVolume filled3 = compounder.finish({{3}, 0.5});
  for (int v = 1; v < 3; ++v) {
    for (int u = 1; u < 4; ++u) {
      const std::size_t index = filled3.grid.index(10, 3 + u, 15 - v);
      INFO("u " << u << " v " << v);
      REQUIRE(filled3.state[index] == VoxelState::kFilled);
      // The mean of the known neighbours: x = 9 holds p, x = 11 holds p + 20.
      REQUIRE(std::abs(filled3.values[index] - (10 * u + v + 1 + 10)) <= 1);
    }
  }
  // With the default kernels (3, 5, 7) nothing is added around the slab (y = 2 or 8, z = 11
  // or 16, x = 1 or 18).
  const CompoundedVolume filled = compounder.finish();
  for (int x = 0; x < 20; ++x) {
    REQUIRE(filled.state[filled.grid.index(x, 2, 13)] == VoxelState::kEmpty);
    REQUIRE(filled.state[filled.grid.index(x, 8, 13)] == VoxelState::kEmpty);
    REQUIRE(filled.state[filled.grid.index(x, 5, 11)] == VoxelState::kEmpty);
    REQUIRE(filled.state[filled.grid.index(x, 5, 16)] == VoxelState::kEmpty);
  }
  REQUIRE(filled.state[filled.grid.index(1, 5, 13)] == VoxelState::kEmpty);
  REQUIRE(filled.state[filled.grid.index(18, 5, 13)] == VoxelState::kEmpty);
  REQUIRE_THROWS_WITH(compounder.finish({{4}, 0.5}), Catch::Contains("kernel_sizes entry 4"));
}

TEST_CASE("Grid from the sweep covers every pixel centre of the valid frames") {
  std::vector<TrackedUsFrame> frames{knownFrame({5, 3, 15}), knownFrame({9.2, 3, 15})};
  TrackedUsFrame invalid = knownFrame({50, 50, 50});
  invalid.pose_valid = false;
  frames.push_back(invalid);
  const VolumeGrid grid = gridFromSweep(frames, 0.5 * kMm, 1 * kMm);
  REQUIRE((grid.origin_m - Eigen::Vector3d(4, 2, 11) * kMm).norm() < 1e-12);
  // 4.2 + 2 mm extent along x at 0.5 mm -> 13 voxels; 6 mm along y -> 13; 5 mm along z -> 11.
  REQUIRE(grid.size == Eigen::Vector3i(13, 13, 11));
  REQUIRE_THROWS_WITH(
      gridFromBox(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()), 0.0),
      Catch::Contains("spacing_m"));
  REQUIRE_THROWS_WITH(
      gridFromBox(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()), 1e-4),
      Catch::Contains("max_voxels"));
}

TEST_CASE("Inclusion scores match a case with known Dice and centroid error") {
  // A 6 x 6 x 6 bright cube in a dark volume; the truth is the same cube one voxel further in x.
  CompoundedVolume volume;
  volume.grid = millimetreGrid();
  volume.values.assign(volume.grid.count(), 40);
  volume.state.assign(volume.grid.count(), VoxelState::kObserved);
  for (int k = 5; k < 11; ++k) {
    for (int j = 5; j < 11; ++j) {
      for (int i = 5; i < 11; ++i) volume.values[volume.grid.index(i, j, k)] = 200;
    }
  }
  const auto truth = [](const Eigen::Vector3d& p) {
    const Eigen::Vector3d v = p / kMm;
    return v.x() > 5.5 && v.x() < 11.5 && v.y() > 4.5 && v.y() < 10.5 && v.z() > 4.5 && v.z() < 10.5
               ? 0
               : -1;
  };
  SegmentationOptions options;
  options.method = ThresholdMethod::kOtsu;
  options.smoothing_radius_voxels = 0;
  const InclusionReport report = evaluateInclusions(volume, truth, options);
  REQUIRE(report.component_count == 1);
  REQUIRE(report.inclusions.size() == 1);
  const InclusionScore& score = report.inclusions[0];
  REQUIRE(score.found);
  REQUIRE(score.true_voxels == 216);
  REQUIRE(score.overlap_voxels == 180);
  REQUIRE(score.dice == Approx(2.0 * 180 / 432));
  REQUIRE(score.centroid_error_m == Approx(1e-3));
  REQUIRE(score.equivalent_diameter_m == Approx(std::cbrt(6.0 * 216 / M_PI) * 1e-3));
  REQUIRE_FALSE(score.dark);
  REQUIRE(report.bright_threshold > 40);
  REQUIRE(report.bright_threshold < 200);
  options.method = ThresholdMethod::kBackgroundSigma;
  REQUIRE(evaluateInclusions(volume, truth, options).inclusions[0].dice == Approx(2.0 * 180 / 432));
  // The same cube dark (a hypoechoic inclusion): found as a dark component, same scores.
  for (std::uint8_t& value : volume.values) value = value == 200 ? 5 : value;
  const InclusionScore dark = evaluateInclusions(volume, truth, options).inclusions[0];
  REQUIRE(dark.found);
  REQUIRE(dark.dark);
  REQUIRE(dark.dice == Approx(2.0 * 180 / 432));
  REQUIRE(dark.centroid_error_m == Approx(1e-3));
}
