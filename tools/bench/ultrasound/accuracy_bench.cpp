// Accuracy of the whole ultrasound chain against the phantom's ground truth (issue 12 item 6):
// a raster sweep over the brain dome with the B-mode simulator (simulateRasterSweep: two passes
// along phantom y, 0.25 mm between frames, each frame cropped to its fully coupled lines),
// compounded into a 0.3 mm grid over the inclusions' region (linear splatting, mean, hole
// filling), segmented and scored by evaluateInclusions over the inclusions larger than 8 mm:
//   us_inclusion_centroid_error_mm_max  worst centroid error, goal <= 1 mm;
//   us_inclusion_dice_min               worst Dice against the true masks, goal >= 0.8.
// tests/ultrasound/accuracy/test_dome_sweep_accuracy.cpp asserts the same chain.
#include <cstdio>
#include <vector>

#include "bench/bench_registry.hpp"
#include "ultrasound/bmode/simulated_sweep.hpp"
#include "ultrasound/compounding/inclusion_metrics.hpp"
#include "ultrasound/compounding/volume_compounder.hpp"

using namespace ius;

IUS_BENCH(us_inclusion_accuracy) {
  const board::Board& board = context.board;
  if (!board.ultrasound || !board.ultrasound->simulation ||
      board.ultrasound->phantom_file.empty()) {
    std::fprintf(stderr, "board '%s' has no ultrasound simulation: skipped\n", board.name.c_str());
    return;
  }
  const ultrasound::Phantom phantom = ultrasound::Phantom::fromBoard(board);
  ultrasound::BmodeSimulator simulator(*board.ultrasound, phantom);
  const std::vector<ultrasound::TrackedUsFrame> frames =
      ultrasound::simulateRasterSweep(simulator, phantom, board.ultrasound->probe);
  const Eigen::Vector3d lo = phantom.baseTPhantom() * Eigen::Vector3d(-0.040, -0.040, 0.024);
  const Eigen::Vector3d hi = phantom.baseTPhantom() * Eigen::Vector3d(0.040, 0.040, 0.058);
  ultrasound::VolumeCompounder compounder(
      ultrasound::gridFromBox(Eigen::AlignedBox3d(lo.cwiseMin(hi), lo.cwiseMax(hi)), 0.3e-3), {});
  for (const ultrasound::TrackedUsFrame& frame : frames) compounder.insert(frame);
  const ultrasound::CompoundedVolume volume = compounder.finish();
  const Eigen::Isometry3d phantom_T_base = phantom.baseTPhantom().inverse();
  const ultrasound::InclusionReport report = ultrasound::evaluateInclusions(
      volume, [&](const Eigen::Vector3d& p) { return phantom.inclusionAt(phantom_T_base * p); });
  ius::bench::report("us_inclusion_centroid_error_mm_max", report.centroidErrorMax(8e-3) * 1e3,
                     "mm");
  ius::bench::report("us_inclusion_dice_min", report.diceMin(8e-3), "ratio");
}
