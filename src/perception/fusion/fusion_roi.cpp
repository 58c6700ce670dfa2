#include "perception/fusion/fusion_roi.hpp"

#include <stdexcept>

namespace ius::perception {

TsdfRoi roiFromMarkerQuad(const std::vector<Eigen::Vector3d>& corners,
                          const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal,
                          const RoiBounds& bounds) {
  if (corners.size() < 3) throw std::invalid_argument("roiFromMarkerQuad: needs >= 3 corners");
  if (!(bounds.height_m > 0.0)) throw std::invalid_argument("fusion.height_m must be positive");
  const Eigen::Vector3d z = plane_normal.normalized();
  Eigen::Vector3d x = corners[1] - corners[0];
  x -= x.dot(z) * z;
  if (x.norm() < 1e-9) x = z.unitOrthogonal();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& c : corners) {
    const Eigen::Vector2d q((c - plane_point).dot(x), (c - plane_point).dot(y));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  lo.array() -= bounds.margin_m;
  hi.array() += bounds.margin_m;
  TsdfRoi roi;
  roi.base_T_grid.linear().col(0) = x;
  roi.base_T_grid.linear().col(1) = y;
  roi.base_T_grid.linear().col(2) = z;
  roi.base_T_grid.translation() = plane_point + lo.x() * x + lo.y() * y - bounds.below_plane_m * z;
  roi.size_m =
      Eigen::Vector3d(hi.x() - lo.x(), hi.y() - lo.y(), bounds.below_plane_m + bounds.height_m);
  return roi;
}

}  // namespace ius::perception
