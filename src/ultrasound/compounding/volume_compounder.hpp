#pragma once
// 3D compounding of a tracked sweep into a voxel grid, PLUS-style (Gobbi and Peters' pixel
// splatting, as in PLUS's vtkPlusVolumeReconstructor):
//   - each pixel goes to its position base_T_image * (u sx, v sy, 0), either into the nearest
//     voxel (kNearestNeighbour) or spread over the 8 voxels around it with trilinear weights
//     (kLinear);
//   - voxels hit more than once keep the weighted mean (kMean), the largest value (kMaximum) or
//     the last one (kLatest);
//   - finish() turns the accumulators into 8-bit values and fills holes: an empty voxel whose
//     cubic neighbourhood (kernel sizes tried in order) holds at least min_known_ratio known
//     voxels takes their mean. A ratio of one half closes gaps between frames up to about half
//     the kernel without growing the swept region outward.
// Frames with pose_valid = false are skipped. Not RT; insert() does not allocate.
//
//   VolumeCompounder compounder(gridFromSweep(frames, 0.3e-3, 1e-3), {});
//   for (const auto& frame : frames) compounder.insert(frame);
//   CompoundedVolume volume = compounder.finish();
#include <cstdint>
#include <vector>

#include "ultrasound/compounding/volume_grid.hpp"
#include "ultrasound/us_frame.hpp"

namespace ius::ultrasound {

enum class Interpolation { kNearestNeighbour, kLinear };
enum class Compounding { kMean, kMaximum, kLatest };

struct CompoundingOptions {
  Interpolation interpolation = Interpolation::kLinear;
  Compounding compounding = Compounding::kMean;
};

struct HoleFillingOptions {
  std::vector<int> kernel_sizes{3, 5, 7};  // odd; empty: no hole filling
  double min_known_ratio = 0.5;            // of the kernel's voxels other than the centre
};

enum class VoxelState : std::uint8_t { kEmpty = 0, kObserved = 1, kFilled = 2 };

struct CompoundedVolume {
  VolumeGrid grid;
  std::vector<std::uint8_t> values;  // grid.count(), x fastest; 0 where empty
  std::vector<VoxelState> state;     // grid.count()

  bool known(std::size_t i) const { return state[i] != VoxelState::kEmpty; }
};

class VolumeCompounder {
 public:
  // Throws VolumeGridError when the grid is empty or a kernel size is not odd and positive.
  VolumeCompounder(const VolumeGrid& grid, const CompoundingOptions& options);

  // Splats the frame's pixels; returns how many landed inside the grid (0 for an invalid pose).
  std::size_t insert(const TrackedUsFrame& frame);

  CompoundedVolume finish(const HoleFillingOptions& holes = {}) const;

  const VolumeGrid& grid() const { return grid_; }
  void clear();

 private:
  struct Accumulator {
    float sum = 0.0f;     // kMean: sum of w * I; kMaximum, kLatest: the value
    float weight = 0.0f;  // > 0: observed
  };
  template <Interpolation kInterpolation, Compounding kCompounding>
  std::size_t splat(const TrackedUsFrame& frame);

  VolumeGrid grid_;
  CompoundingOptions options_;
  std::vector<Accumulator> accumulators_;
};

// Fills the holes of a volume in place (what finish() does after compounding).
void fillHoles(CompoundedVolume& volume, const HoleFillingOptions& holes);

}  // namespace ius::ultrasound
