#include "ultrasound/compounding/volume_grid.hpp"

#include <cmath>
#include <sstream>
#include <string>

namespace ius::ultrasound {

VolumeGrid gridFromBox(const Eigen::AlignedBox3d& box_m, double spacing_m, std::size_t max_voxels) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    throw VolumeGridError("voxel grid: spacing_m must be positive and finite, got " +
                          std::to_string(spacing_m));
  }
  if (box_m.isEmpty() || !box_m.min().allFinite() || !box_m.max().allFinite()) {
    std::ostringstream out;
    out << "voxel grid: box [" << box_m.min().transpose() << "] - [" << box_m.max().transpose()
        << "] m is empty or not finite";
    throw VolumeGridError(out.str());
  }
  VolumeGrid grid;
  grid.spacing_m = spacing_m;
  grid.origin_m = box_m.min();
  double voxels = 1.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double extent = box_m.max()(axis) - box_m.min()(axis);
    const double n = std::floor(extent / spacing_m + 1e-9) + 1.0;
    voxels *= n;
    if (voxels > static_cast<double>(max_voxels)) {
      std::ostringstream out;
      out << "voxel grid: box [" << box_m.min().transpose() << "] - [" << box_m.max().transpose()
          << "] m at spacing_m " << spacing_m << " needs more than max_voxels " << max_voxels;
      throw VolumeGridError(out.str());
    }
    grid.size(axis) = static_cast<int>(n);
  }
  return grid;
}

void extendSweepBounds(Eigen::AlignedBox3d& box, const TrackedUsFrame& frame) {
  if (!frame.pose_valid || frame.image.width <= 0 || frame.image.height <= 0) return;
  const double u_max = (frame.image.width - 1) * frame.image.spacing_x_m;
  const double v_max = (frame.image.height - 1) * frame.image.spacing_y_m;
  for (double u : {0.0, u_max}) {
    for (double v : {0.0, v_max}) box.extend(frame.base_T_image * Eigen::Vector3d(u, v, 0.0));
  }
}

Eigen::AlignedBox3d sweepBounds(const std::vector<TrackedUsFrame>& frames) {
  Eigen::AlignedBox3d box;  // empty
  for (const TrackedUsFrame& frame : frames) extendSweepBounds(box, frame);
  return box;
}

VolumeGrid gridFromSweep(const std::vector<TrackedUsFrame>& frames, double spacing_m,
                         double margin_m) {
  Eigen::AlignedBox3d box = sweepBounds(frames);
  if (box.isEmpty()) throw VolumeGridError("voxel grid: the sweep has no frame with a valid pose");
  box.min().array() -= margin_m;
  box.max().array() += margin_m;
  return gridFromBox(box, spacing_m);
}

}  // namespace ius::ultrasound
