#include "control/safety/probe_speed_zone.hpp"

#include <algorithm>

namespace ius::safety {

double distanceToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& min,
                     const Eigen::Vector3d& max) noexcept {
  const Eigen::Vector3d outside = (min - p).cwiseMax(p - max).cwiseMax(0.0);
  return outside.norm();
}

double probeSpeedLimitAt(const board::Limits& limits, const Eigen::Vector3d& tcp,
                         const Eigen::Vector3d* camera, double planning_clearance_m) noexcept {
  const board::FreeSpaceSpeed& zone = limits.free_space;
  if (!zone.enabled) return limits.probe_speed_max_m_s;
  const double clearance = zone.clearance_m + planning_clearance_m;
  // A NaN position compares false: the near-tissue limit.
  const bool tcp_free = distanceToBox(tcp, zone.tissue_min, zone.tissue_max) > clearance;
  const bool camera_free =
      camera == nullptr || distanceToBox(*camera, zone.tissue_min, zone.tissue_max) > clearance;
  return tcp_free && camera_free ? zone.probe_speed_max_m_s : limits.probe_speed_max_m_s;
}

double sampledPathLimit(const board::Limits& limits, const Eigen::Vector3d* tcp,
                        const Eigen::Vector3d* camera, int count, int k, int stride) noexcept {
  double spacing = 0.0;
  for (int j : {k - stride, k + stride}) {
    j = std::clamp(j, 0, count - 1);
    spacing = std::max(spacing, (tcp[j] - tcp[k]).norm());
    if (camera != nullptr) spacing = std::max(spacing, (camera[j] - camera[k]).norm());
  }
  return probeSpeedLimitAt(limits, tcp[k], camera != nullptr ? &camera[k] : nullptr,
                           kPlanningClearanceM + 0.5 * spacing);
}

}  // namespace ius::safety
