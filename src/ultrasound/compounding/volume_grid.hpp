#pragma once
// The voxel grid a sweep is compounded into: axis-aligned in the robot base frame, cubic voxels,
// x fastest in memory. Its region comes from the sweep (the bounding box of the valid frames'
// image corners, plus a margin) or is given (e.g. the box of the scan chart's region).
#include <Eigen/Geometry>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "ultrasound/us_frame.hpp"

namespace ius::ultrasound {

struct VolumeGridError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct VolumeGrid {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  // centre of voxel (0, 0, 0), base frame
  double spacing_m = 0.0;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();  // voxels along base x, y, z

  std::size_t count() const { return static_cast<std::size_t>(size.x()) * size.y() * size.z(); }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * size.y() + j) * size.x() + i;
  }
  Eigen::Vector3d centre(int i, int j, int k) const {
    return origin_m + spacing_m * Eigen::Vector3d(i, j, k);
  }
  // Continuous voxel coordinates of a base point (voxel centres at integers).
  Eigen::Vector3d voxelCoordinates(const Eigen::Vector3d& base_point) const {
    return (base_point - origin_m) / spacing_m;
  }
};

// Voxels covering the box (voxel centres from box.min() on, until the box's max is covered).
// Throws VolumeGridError naming spacing_m or the box when empty, non-finite, or above max_voxels.
VolumeGrid gridFromBox(const Eigen::AlignedBox3d& box_m, double spacing_m,
                       std::size_t max_voxels = std::size_t{1} << 30);

// The four image corners (pixel centres of the outer rows and columns) of each valid frame.
Eigen::AlignedBox3d sweepBounds(const std::vector<TrackedUsFrame>& frames);
void extendSweepBounds(Eigen::AlignedBox3d& box, const TrackedUsFrame& frame);

// gridFromBox over sweepBounds grown by margin_m on every side (throws when no frame is valid).
VolumeGrid gridFromSweep(const std::vector<TrackedUsFrame>& frames, double spacing_m,
                         double margin_m = 0.0);

}  // namespace ius::ultrasound
