#pragma once
// A region on the surface chart, in surface coordinates (s1, s2) in metres: the area a scan
// pattern covers and the coverage is measured over. A simple polygon (either orientation), from
// a rectangle, a vertex list, or the command-line text "rect:S1MIN,S2MIN,S1MAX,S2MAX" or
// "poly:S1,S2;S1,S2;...".
//
// Contract: every constructor validates (>= 3 vertices, finite, |s| <= kChartExtentMaxM, no
// repeated consecutive vertex, edges that do not cross or touch except at shared corners, area
// > 0) and throws ChartRegionError naming the field and the value. contains() counts the
// boundary as inside (within kBoundaryTolerance), so waypoints on the boundary are in the region.
// Not RT (allocates).
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace ius::scan_plan {

// The chart is usable within |s1|, |s2| <= 0.3 m (the command protocol's surface limit).
inline constexpr double kChartExtentMaxM = 0.3;
inline constexpr double kBoundaryTolerance = 1e-9;  // m

struct ChartRegionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ChartBounds {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
};

struct ChartRegion {
  std::vector<Eigen::Vector2d> polygon;  // vertices in order, not repeated at the end

  // Axis-aligned; throws when min >= max or a bound is out of range.
  static ChartRegion rectangle(double s1_min, double s2_min, double s1_max, double s2_max);
  static ChartRegion fromPolygon(std::vector<Eigen::Vector2d> vertices);

  // Throws ChartRegionError naming the field and the value, e.g.
  // "region: vertex 2 s1 = 0.45 is outside [-0.3, 0.3] m".
  void validate() const;
  double area() const;  // m^2, positive for either orientation
  bool contains(const Eigen::Vector2d& point) const;
  ChartBounds bounds() const;
  double perimeter() const;
  // The point of the boundary closest to `point`, and its arc length from vertex 0.
  Eigen::Vector2d closestBoundaryPoint(const Eigen::Vector2d& point, double* arc_m = nullptr) const;
  // The boundary point at arc length `arc_m` from vertex 0 (wrapped).
  Eigen::Vector2d boundaryPointAt(double arc_m) const;
};

// "rect:S1MIN,S2MIN,S1MAX,S2MAX" or "poly:S1,S2;S1,S2;S1,S2[;...]" (metres). Throws
// ChartRegionError quoting the text, e.g. "region 'rect:0,0,0.1': expected 4 numbers ...".
ChartRegion parseChartRegion(std::string_view text);

// "[[s1,s2],[s1,s2],...]" with 9 significant digits: run.json and coverage.json's "region".
std::string regionJson(const ChartRegion& region);

}  // namespace ius::scan_plan
