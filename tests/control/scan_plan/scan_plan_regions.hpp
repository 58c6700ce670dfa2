#pragma once
// The regions the scan-plan tests share, with their analytic areas.
#include <cmath>

#include "control/scan_plan/chart_region.hpp"

namespace scan_plan_test {

using ius::scan_plan::ChartRegion;
using Vec2 = Eigen::Vector2d;

// 80 x 50 mm, off the chart origin.
inline ChartRegion rectangleRegion() {
  return ChartRegion::rectangle(-0.03, -0.01, 0.05, 0.04);
}

// An L: 80 x 30 mm foot, 30 x 50 mm upright; area 3.9e-3 m^2.
inline ChartRegion lShapeRegion() {
  return ChartRegion::fromPolygon({Vec2(0.0, 0.0), Vec2(0.08, 0.0), Vec2(0.08, 0.03),
                                   Vec2(0.03, 0.03), Vec2(0.03, 0.08), Vec2(0.0, 0.08)});
}

// A regular hexagon of circumradius r about c, rotated by `turn`: area 3 sqrt(3) / 2 r^2.
inline ChartRegion hexagonRegion(double r = 0.04, Vec2 c = Vec2(0.01, -0.02), double turn = 0.2) {
  std::vector<Vec2> vertices;
  for (int k = 0; k < 6; ++k) {
    const double angle = turn + k * M_PI / 3.0;
    vertices.push_back(c + r * Vec2(std::cos(angle), std::sin(angle)));
  }
  return ChartRegion::fromPolygon(vertices);
}

}  // namespace scan_plan_test
