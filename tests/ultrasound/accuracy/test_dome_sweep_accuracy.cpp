// The whole image chain against the phantom's ground truth (issue 12 item 6): a raster sweep over
// the brain dome with the B-mode simulator (two passes, 0.25 mm between frames), compounded into
// a 0.3 mm grid (linear splatting, mean), segmented and scored by evaluateInclusions. Every
// inclusion larger than 8 mm is found within 1 mm of its true centroid
// (us_inclusion_centroid_error_mm_max) with Dice at least 0.8 (us_inclusion_dice_min).
#include <catch2/catch.hpp>

#include <cstdio>

#include "../us_test_support.hpp"
#include "ultrasound/bmode/simulated_sweep.hpp"
#include "ultrasound/compounding/inclusion_metrics.hpp"
#include "ultrasound/compounding/volume_compounder.hpp"

using namespace ius;
using namespace ius::ultrasound;

TEST_CASE("A raster sweep over the dome finds every inclusion over 8 mm within 1 mm") {
  const board::Ultrasound& us = *ustest::simBoard().ultrasound;
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator simulator(us, phantom);
  const std::vector<TrackedUsFrame> frames = simulateRasterSweep(simulator, phantom, us.probe);
  REQUIRE(frames.size() > 500);
  // The region of the inclusions (phantom frame) in the base frame: the phantom is not rotated.
  const Eigen::Vector3d lo = phantom.baseTPhantom() * Eigen::Vector3d(-0.040, -0.040, 0.024);
  const Eigen::Vector3d hi = phantom.baseTPhantom() * Eigen::Vector3d(0.040, 0.040, 0.058);
  VolumeCompounder compounder(gridFromBox(Eigen::AlignedBox3d(lo, hi), 0.3e-3), {});
  for (const TrackedUsFrame& frame : frames) compounder.insert(frame);
  const CompoundedVolume volume = compounder.finish();
  const Eigen::Isometry3d phantom_T_base = phantom.baseTPhantom().inverse();
  const InclusionReport report = evaluateInclusions(
      volume, [&](const Eigen::Vector3d& p) { return phantom.inclusionAt(phantom_T_base * p); });
  std::printf("background median %.1f sigma %.2f, bright > %.1f, dark < %.1f\n",
              report.background_median, report.background_sigma, report.bright_threshold,
              report.dark_threshold);
  for (const InclusionScore& s : report.inclusions) {
    if (s.inclusion < 0) continue;
    std::printf(
        "%-12s d %5.1f mm found %d dark %d observed %.2f error %5.2f mm Dice %.3f (seg %zu true "
        "%zu)\n",
        phantom.inclusion(s.inclusion).name.c_str(), s.equivalent_diameter_m * 1e3, s.found, s.dark,
        s.observed_fraction, s.centroid_error_m * 1e3, s.dice, s.segmented_voxels, s.true_voxels);
  }
  std::printf("us_inclusion_centroid_error_mm_max %.3f\nus_inclusion_dice_min %.3f\n",
              report.centroidErrorMax(8e-3) * 1e3, report.diceMin(8e-3));
  CHECK(report.centroidErrorMax(8e-3) <= 1e-3);
  CHECK(report.diceMin(8e-3) >= 0.8);
}
