// Accuracy of the whole chain on a synthetic tracked sweep (test support: an analytic sphere
// phantom with fixed speckle, sliced at each frame's true pose; the poses the compounder uses
// come from the recorder's interpolation of 1 kHz probe poses): every inclusion of 8 mm or more
// (bright, and a dark one) is found within 1 mm of its true centroid with Dice >= 0.8, for each
// splatting and
// compounding mode; and recording through a sequence file changes nothing.
#include <catch2/catch.hpp>

#include <filesystem>

#include "synthetic_sweep.hpp"
#include "ultrasound/compounding/inclusion_metrics.hpp"
#include "ultrasound/compounding/volume_compounder.hpp"
#include "ultrasound/recording/sequence_file.hpp"

using namespace ius::ultrasound;

namespace {

const std::vector<RecordedFrame>& sweep() {
  // 128 lines x 256 samples over 38 x 50 mm (the simulator's minimum line count) keeps the
  // test short; the board's full image size is the bench's.
  test::SweepSpec spec;
  spec.width = 128;
  spec.height = 256;
  static const std::vector<RecordedFrame> frames = test::recordSweep(test::spherePhantom(), spec);
  return frames;
}

CompoundedVolume compound(const std::vector<TrackedUsFrame>& frames,
                          const CompoundingOptions& options) {
  VolumeCompounder compounder(gridFromSweep(frames, 0.3e-3, 0.6e-3), options);
  for (const TrackedUsFrame& frame : frames) compounder.insert(frame);
  return compounder.finish();
}

void requireAccurate(const CompoundedVolume& volume) {
  const test::SpherePhantom phantom = test::spherePhantom();
  const InclusionReport report =
      evaluateInclusions(volume, [&](const Eigen::Vector3d& p) { return phantom.inclusionAt(p); });
  int scored = 0;
  for (const InclusionScore& score : report.inclusions) {
    INFO("inclusion " << score.inclusion << " diameter " << score.equivalent_diameter_m * 1e3
                      << " mm, centroid error " << score.centroid_error_m * 1e3 << " mm, Dice "
                      << score.dice << ", observed " << score.observed_fraction << ", dark "
                      << score.dark);
    if (score.equivalent_diameter_m < 8e-3) continue;
    ++scored;
    REQUIRE(score.found);
    REQUIRE(score.observed_fraction > 0.99);
    REQUIRE(score.centroid_error_m < 1e-3);
    REQUIRE(score.dice >= 0.8);
    REQUIRE(score.dark == (phantom.spheres[score.inclusion].mean < phantom.background_mean));
  }
  REQUIRE(scored == 5);
  REQUIRE(report.centroidErrorMax(8e-3) < 1e-3);
  REQUIRE(report.diceMin(8e-3) >= 0.8);
}

}  // namespace

TEST_CASE("Each compounding mode finds every inclusion within 1 mm with Dice 0.8") {
  const std::vector<RecordedFrame>& frames = sweep();
  REQUIRE(frames.size() == 128);  // 3.2 s at 40 Hz: a frame every 0.25 mm
  for (const RecordedFrame& r : frames) REQUIRE(r.frame.pose_valid);
  SECTION("linear splatting and mean compounding") {
    requireAccurate(
        compound(test::trackedFrames(frames), {Interpolation::kLinear, Compounding::kMean}));
  }
  SECTION("nearest-neighbour splatting and mean compounding") {
    requireAccurate(compound(test::trackedFrames(frames),
                             {Interpolation::kNearestNeighbour, Compounding::kMean}));
  }
  SECTION("nearest-neighbour splatting and maximum compounding") {
    requireAccurate(compound(test::trackedFrames(frames),
                             {Interpolation::kNearestNeighbour, Compounding::kMaximum}));
  }
}

TEST_CASE("A sweep read back from its sequence file compounds to the same volume") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "ius_us_compounding_test";
  std::filesystem::create_directories(dir);
  writeSequenceMha(dir / "sweep.mha", sweep());
  const std::vector<RecordedFrame> read = readSequenceMha(dir / "sweep.mha");
  const CompoundingOptions options{Interpolation::kLinear, Compounding::kMean};
  const CompoundedVolume original = compound(test::trackedFrames(sweep()), options);
  const CompoundedVolume reread = compound(test::trackedFrames(read), options);
  REQUIRE(reread.grid.size == original.grid.size);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < original.values.size(); ++i) {
    differ +=
        std::abs(original.values[i] - reread.values[i]) > 1 || original.state[i] != reread.state[i];
  }
  REQUIRE(differ == 0);
}
