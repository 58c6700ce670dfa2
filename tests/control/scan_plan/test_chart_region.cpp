// ChartRegion: construction, validation errors naming the field and the value, area, contains,
// and the command-line text form whose errors quote the text.
#include <catch2/catch.hpp>

#include "scan_plan_regions.hpp"

using ius::scan_plan::ChartRegion;
using ius::scan_plan::ChartRegionError;
using ius::scan_plan::parseChartRegion;
using scan_plan_test::Vec2;

namespace {

std::string errorOf(const std::function<void()>& make) {
  try {
    make();
  } catch (const ChartRegionError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("chart region area and contains match the analytic L shape") {
  const ChartRegion l = scan_plan_test::lShapeRegion();
  CHECK(l.area() == Approx(0.08 * 0.03 + 0.03 * 0.05));
  CHECK(l.contains(Vec2(0.07, 0.01)));        // in the foot
  CHECK(l.contains(Vec2(0.01, 0.07)));        // in the upright
  CHECK_FALSE(l.contains(Vec2(0.06, 0.06)));  // in the notch
  CHECK(l.contains(Vec2(0.05, 0.03)));        // on the inner edge: boundary is inside
  CHECK(l.contains(Vec2(0.03, 0.03)));        // the inner corner
  CHECK_FALSE(l.contains(Vec2(0.081, 0.01)));
  CHECK_FALSE(l.contains(Vec2(-1e-6, 0.04)));
  // Reversed orientation: the same region.
  std::vector<Vec2> reversed(l.polygon.rbegin(), l.polygon.rend());
  const ChartRegion r = ChartRegion::fromPolygon(reversed);
  CHECK(r.area() == Approx(l.area()));
  CHECK_FALSE(r.contains(Vec2(0.06, 0.06)));
  const auto box = l.bounds();
  CHECK(box.min.isApprox(Vec2(0, 0)));
  CHECK(box.max.isApprox(Vec2(0.08, 0.08)));
  CHECK(scan_plan_test::hexagonRegion(0.04).area() == Approx(1.5 * std::sqrt(3.0) * 0.04 * 0.04));
}

TEST_CASE("chart region validation names the field and the value") {
  CHECK_THAT(errorOf([] {
               ChartRegion::fromPolygon({Vec2(0, 0), Vec2(0.1, 0)});
             }),
             Catch::Contains("vertices = 2"));
  CHECK_THAT(errorOf([] {
               ChartRegion::fromPolygon({Vec2(0, 0), Vec2(0.45, 0), Vec2(0, 0.1)});
             }),
             Catch::Contains("vertex 1 s1 = 0.45 is outside [-0.3, 0.3] m"));
  CHECK_THAT(errorOf([] {
               ChartRegion::fromPolygon({Vec2(0, 0), Vec2(0.1, NAN), Vec2(0, 0.1)});
             }),
             Catch::Contains("vertex 1 s2 = nan is not finite"));
  // A bow tie: edges 0-1 and 2-3 cross.
  CHECK_THAT(errorOf([] {
               ChartRegion::fromPolygon({Vec2(0, 0), Vec2(0.1, 0.1), Vec2(0.1, 0), Vec2(0, 0.1)});
             }),
             Catch::Contains("not simple") && Catch::Contains("edge 0-1"));
  // Collinear: no area (and it folds back).
  CHECK_FALSE(errorOf([] {
                ChartRegion::fromPolygon({Vec2(0, 0), Vec2(0.1, 0), Vec2(0.05, 0)});
              }).empty());
  CHECK_THAT(errorOf([] {
               ChartRegion::fromPolygon({Vec2(0, 0), Vec2(0, 0), Vec2(0.05, 0.1)});
             }),
             Catch::Contains("repeats vertex 0"));
  CHECK_THAT(errorOf([] { ChartRegion::rectangle(0.1, 0.0, 0.05, 0.1); }),
             Catch::Contains("s1_max = 0.05 must be > s1_min = 0.1"));
}

TEST_CASE("chart region text form parses rect and poly") {
  const ChartRegion rect = parseChartRegion("rect:-0.02,-0.01,0.04,0.03");
  CHECK(rect.area() == Approx(0.06 * 0.04));
  CHECK(rect.polygon.size() == 4);
  const ChartRegion poly = parseChartRegion("poly:0,0;0.08,0;0.08,0.03;0.03,0.03;0.03,0.08;0,0.08");
  CHECK(poly.area() == Approx(scan_plan_test::lShapeRegion().area()));
  CHECK(ius::scan_plan::regionJson(rect) ==
        "[[-0.02, -0.01], [0.04, -0.01], [0.04, 0.03], "
        "[-0.02, 0.03]]");
}

TEST_CASE("chart region parse errors quote the text") {
  const auto parseError = [](const std::string& text) {
    return errorOf([&] { parseChartRegion(text); });
  };
  CHECK_THAT(parseError("rect:0,0,0.1"),
             Catch::StartsWith("region 'rect:0,0,0.1': expected 4 numbers"));
  CHECK_THAT(parseError("rect:0,0,x,0.1"),
             Catch::Contains("'rect:0,0,x,0.1'") && Catch::Contains("s1_max = 'x'"));
  CHECK_THAT(parseError("rect:0,0,0.5,0.1"),
             Catch::Contains("'rect:0,0,0.5,0.1'") && Catch::Contains("0.5 is outside"));
  CHECK_THAT(parseError("poly:0,0;0.1,0.1;0.1,0;0,0.1"),
             Catch::Contains("'poly:0,0;0.1,0.1;0.1,0;0,0.1'") && Catch::Contains("not simple"));
  CHECK_THAT(parseError("poly:0,0;0.1;0,0.1"), Catch::Contains("vertex 1 = '0.1': expected S1,S2"));
  CHECK_THAT(parseError("poly:0,0;0.1,0"), Catch::Contains("vertices = 2"));
  CHECK_THAT(parseError("circle:0,0,0.1"),
             Catch::Contains("'circle:0,0,0.1'") && Catch::Contains("expected rect:"));
  CHECK_THAT(parseError(""), Catch::StartsWith("region '':"));
}
