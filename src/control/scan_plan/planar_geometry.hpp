#pragma once
// The small plane-geometry pieces the chart region, the scan patterns and the coverage map share.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ius::scan_plan {

// z of the 3D cross product of (a, 0) and (b, 0).
inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Counter-clockwise convex hull (Andrew's monotone chain), collinear points dropped.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

// A value in an error message: 6 significant digits.
std::string formatNumber(double value);

}  // namespace ius::scan_plan
