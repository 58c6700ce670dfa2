#pragma once
// The fusion ROI: the box spanned by the marker quad in the plane, from a little below the plane
// up to a height bound, with axes along the plane (z = plane normal).
#include <vector>

#include "perception/fusion/tsdf_volume.hpp"

namespace ius::perception {

struct RoiBounds {
  double below_plane_m = 0.006;  // keeps the table's zero crossing inside, for a clean cut
  double height_m = 0.08;        // the phantom's maximum height above the plane
  double margin_m = 0.0;         // grows (or, negative, shrinks) the quad in the plane
};

// corners: the marker corners in the base frame (any number >= 3); the box's x axis follows the
// first two corners' direction projected onto the plane.
TsdfRoi roiFromMarkerQuad(const std::vector<Eigen::Vector3d>& corners,
                          const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal,
                          const RoiBounds& bounds);

}  // namespace ius::perception
