// Raster and coverage patterns against analytic cases: line counts, directions, every waypoint in
// the region, coverage >= 99 % of a rectangle, an L and a hexagon when the pattern is swept with
// the board's footprint, and a raster spaced wider than the footprint leaving the analytic share.
#include <cmath>
#include <sstream>

#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "control/scan_plan/coverage_map.hpp"
#include "control/scan_plan/scan_pattern.hpp"
#include "scan_plan_regions.hpp"

using namespace ius::scan_plan;
using scan_plan_test::Vec2;

namespace {

// The pattern as a trajectory: samples every 0.5 mm, the lateral axis across the lines.
void sweepTrajectory(CoverageMap& map, const ScanPattern& pattern) {
  const double yaw = pattern.direction_rad + M_PI / 2.0;
  for (std::size_t i = 0; i + 1 < pattern.waypoints.size(); ++i) {
    const Vec2 a = pattern.waypoints[i], b = pattern.waypoints[i + 1];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.0005)));
    for (int k = 0; k < steps; ++k) {
      const Vec2 p = a + (static_cast<double>(k) / steps) * (b - a);
      map.addPose(p.x(), p.y(), yaw);
    }
  }
  map.addPose(pattern.waypoints.back().x(), pattern.waypoints.back().y(), yaw);
}

ChartRegion rotatedRectangle(double length, double width, double angle, Vec2 centre) {
  const Vec2 u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
  return ChartRegion::fromPolygon(
      {centre - 0.5 * length * u - 0.5 * width * v, centre + 0.5 * length * u - 0.5 * width * v,
       centre + 0.5 * length * u + 0.5 * width * v, centre - 0.5 * length * u + 0.5 * width * v});
}

void requireInRegion(const ChartRegion& region, const ScanPattern& pattern) {
  for (std::size_t i = 0; i < pattern.waypoints.size(); ++i) {
    INFO("waypoint " << i << " (" << pattern.waypoints[i].transpose() << ")");
    CHECK(region.contains(pattern.waypoints[i]));
    CHECK(pattern.waypoints[i].cwiseAbs().maxCoeff() <= 0.3);
  }
}

}  // namespace

TEST_CASE("coverage pattern on a rectangle has ceil of width over spacing lines") {
  struct Case {
    double length, width, angle, aperture, overlap;
  };
  const Case cases[] = {{0.08, 0.05, 0.0, 0.010, 0.0},  {0.08, 0.05, 0.0, 0.010, 0.3},
                        {0.05, 0.08, 0.0, 0.038, 0.2},  {0.10, 0.04, 0.5, 0.012, 0.1},
                        {0.06, 0.03, 2.0, 0.038, 0.5},  {0.06, 0.006, 1.0, 0.038, 0.2},
                        {0.09, 0.0304, 0.0, 0.038, 0.2}};
  for (const Case& c : cases) {
    const double long_side = std::max(c.length, c.width), short_side = std::min(c.length, c.width);
    const double along = c.length >= c.width ? c.angle : c.angle + M_PI / 2.0;
    const ChartRegion region = rotatedRectangle(c.length, c.width, c.angle, Vec2(0.01, 0.02));
    PatternSpec spec;
    spec.aperture_m = c.aperture;
    spec.overlap = c.overlap;
    const ScanPattern pattern = planCoverage(region, spec);
    const double spacing = c.aperture * (1.0 - c.overlap);
    INFO("rectangle " << c.length << " x " << c.width << " at " << c.angle << " rad, spacing "
                      << spacing);
    CHECK(pattern.lines == static_cast<int>(std::ceil(short_side / spacing - 1e-9)));
    CHECK(pattern.line_spacing_m <= spacing + 1e-12);
    // Along the long side (mod pi).
    CHECK(std::abs(std::sin(pattern.direction_rad - along)) < 1e-9);
    // Boustrophedon: two waypoints per line, lines joined straight along the short sides.
    CHECK(pattern.waypoints.size() == 2u * static_cast<std::size_t>(pattern.lines));
    const double expected_length =
        pattern.lines * long_side + (pattern.lines - 1) * pattern.line_spacing_m;
    CHECK(pattern.length_m == Approx(expected_length).epsilon(1e-9));
    requireInRegion(region, pattern);
  }
}

TEST_CASE("coverage pattern sweeps at least 99 percent of a rectangle an L a hexagon and a U") {
  const ius::board::Board board = ius::board::loadBoard(IUS_BOARDS_DIR "/sim");
  const ProbeFootprint footprint = footprintFromBoard(board);
  CHECK(footprint.half_width_m == Approx(0.019));
  CHECK(footprint.half_length_m == Approx(0.006));
  PatternSpec spec = patternSpecFromBoard(board);
  CHECK(spec.aperture_m == Approx(0.038));
  struct Named {
    const char* name;
    ChartRegion region;
  };
  const Named regions[] = {
      {"rectangle", scan_plan_test::rectangleRegion()},
      {"L", scan_plan_test::lShapeRegion()},
      {"hexagon", scan_plan_test::hexagonRegion()},
      // Two lines' intervals per line over the prongs: several cells.
      {"U", ChartRegion::fromPolygon({Vec2(0, 0), Vec2(0.09, 0), Vec2(0.09, 0.07), Vec2(0.06, 0.07),
                                      Vec2(0.06, 0.03), Vec2(0.03, 0.03), Vec2(0.03, 0.07),
                                      Vec2(0, 0.07)})}};
  // The board's probe (38 x 12 mm, a few lines per region) and a narrow one (8 x 3 mm: many
  // lines, the L split into cells, transitions along the slanted and the inner edges).
  const ProbeFootprint narrow{0.004, 0.0015};
  for (const ProbeFootprint& probe : {footprint, narrow})
    for (double overlap : {0.0, 0.2, 0.5}) {
      spec.overlap = overlap;
      spec.aperture_m = 2.0 * probe.half_width_m;
      for (const Named& r : regions) {
        const ScanPattern pattern = planCoverage(r.region, spec);
        requireInRegion(r.region, pattern);
        CoverageMap map(r.region, 0.0005, probe);
        sweepTrajectory(map, pattern);
        std::ostringstream lines;
        for (const std::string& line : pathCommandLines(pattern)) lines << "\n  " << line;
        INFO(r.name << " aperture " << spec.aperture_m << " overlap " << overlap << ": "
                    << pattern.lines << " lines, " << pattern.waypoints.size()
                    << " waypoints, coverage " << map.coveragePct() << " %" << lines.str());
        CHECK(map.coveragePct() >= 99.0);
      }
    }
}

TEST_CASE("raster spaced wider than the footprint leaves the analytic share uncovered") {
  // 80 x 80 mm; lines along s1 at spacing s, footprint a wide across them: a / s of the region
  // is under the lines when the band of lines spans the box exactly (80 mm = n s).
  const ChartRegion region = ChartRegion::rectangle(0.0, 0.0, 0.08, 0.08);
  struct Case {
    double spacing, aperture;
    int lines;
  };
  for (const Case& c :
       {Case{0.02, 0.01, 4}, Case{0.016, 0.008, 5}, Case{0.02, 0.015, 4}, Case{0.01, 0.01, 8}}) {
    PatternSpec spec;
    spec.aperture_m = c.spacing;  // planned for a probe this wide ...
    spec.overlap = 0.0;
    const ScanPattern pattern = planRaster(region, spec);
    REQUIRE(pattern.lines == c.lines);
    REQUIRE(pattern.waypoints.size() == 2u * c.lines);
    // ... swept by one c.aperture wide: only along the lines (the transitions cross them).
    CoverageMap map(region, 0.0005);
    for (int k = 0; k < pattern.lines; ++k) {
      const Vec2 a = pattern.waypoints[2 * k], b = pattern.waypoints[2 * k + 1];
      CHECK(a.y() == Approx(c.spacing * (k + 0.5)));
      CHECK(std::abs(a.x() - b.x()) == Approx(0.08));
      map.sweep(a, b, 0.5 * c.aperture, 0.006, M_PI / 2.0);
    }
    INFO("spacing " << c.spacing << " aperture " << c.aperture);
    CHECK(map.coveragePct() == Approx(100.0 * c.aperture / c.spacing).margin(0.7));
  }
}

TEST_CASE("raster follows its direction and keeps the spacing") {
  const ChartRegion region = scan_plan_test::hexagonRegion();
  PatternSpec spec;
  spec.aperture_m = 0.01;
  spec.overlap = 0.25;
  spec.direction_rad = 0.7;
  const ScanPattern pattern = planRaster(region, spec);
  const Vec2 along(std::cos(0.7), std::sin(0.7)), across(-along.y(), along.x());
  REQUIRE(pattern.lines >= 2);
  for (int k = 0; k < pattern.lines; ++k) {
    const Vec2 a = pattern.waypoints[2 * k], b = pattern.waypoints[2 * k + 1];
    CHECK(std::abs((b - a).normalized().dot(across)) < 1e-9);
    if (k > 0) CHECK((a - pattern.waypoints[2 * k - 1]).dot(across) == Approx(0.0075));
  }
  CHECK(pattern.line_spacing_m == Approx(0.0075));
}

TEST_CASE("pattern spec errors name the field and the value") {
  const ChartRegion region = scan_plan_test::rectangleRegion();
  const auto errorOf = [&](PatternSpec spec) -> std::string {
    try {
      planCoverage(region, spec);
    } catch (const PatternSpecError& e) {
      return e.what();
    }
    return "";
  };
  PatternSpec spec;
  spec.overlap = 0.95;
  CHECK_THAT(errorOf(spec), Catch::Contains("overlap = 0.95 is outside [0, 0.9]"));
  spec = {};
  spec.aperture_m = 0.0;
  CHECK_THAT(errorOf(spec), Catch::Contains("aperture_m = 0"));
  spec = {};
  spec.speed_m_s = -0.01;
  CHECK_THAT(errorOf(spec), Catch::Contains("speed_m_s = -0.01"));
  spec = {};
  spec.margin_m = 0.03;
  CHECK_THAT(errorOf(spec), Catch::Contains("margin_m = 0.03"));
  // A raster whose box corners turn off the chart.
  spec = {};
  spec.direction_rad = M_PI / 4.0;
  const ChartRegion corner = ChartRegion::rectangle(0.2, 0.2, 0.3, 0.3);
  CHECK_THROWS_WITH(planRaster(corner, spec), Catch::Contains("is outside [-0.3, 0.3] m"));
}

TEST_CASE("path command lines carry the pattern within 24 points and 512 bytes") {
  PatternSpec spec;
  spec.aperture_m = 0.004;
  spec.speed_m_s = 0.01;
  const ChartRegion region = ChartRegion::rectangle(-0.29, -0.29, -0.2, -0.2);
  const ScanPattern pattern = planCoverage(region, spec);
  const std::vector<std::string> lines = pathCommandLines(pattern);
  std::size_t points = 0;
  for (const std::string& line : lines) {
    CHECK(line.size() < 512);
    std::istringstream words(line);
    std::string name;
    double speed = 0.0, s1 = 0.0, s2 = 0.0;
    words >> name >> speed;
    CHECK(name == "path");
    CHECK(speed == Approx(0.01));
    std::size_t here = 0;
    while (words >> s1 >> s2) {
      CHECK(s1 == Approx(pattern.waypoints[points + here].x()).margin(1e-6));
      CHECK(s2 == Approx(pattern.waypoints[points + here].y()).margin(1e-6));
      ++here;
    }
    CHECK(here <= 24);
    points += here;
  }
  CHECK(points == pattern.waypoints.size());
}

TEST_CASE("coverage margin keeps the lines and their ends inside by the margin") {
  const ChartRegion region = scan_plan_test::rectangleRegion();  // s1 -0.03..0.05, s2 -0.01..0.04
  PatternSpec spec;
  spec.aperture_m = 0.01;
  spec.overlap = 0.0;
  spec.margin_m = 0.002;
  const ScanPattern pattern = planCoverage(region, spec);
  // 50 mm less 2 x 2 mm across at 10 mm: ceil(4.6) = 5 lines, the outer ones 5 mm in from the
  // margin.
  CHECK(pattern.lines == 5);
  for (const Vec2& p : pattern.waypoints) {
    CHECK(p.x() >= -0.03 + 0.002 - 1e-12);
    CHECK(p.x() <= 0.05 - 0.002 + 1e-12);
    CHECK(p.y() >= -0.01 + 0.002 + 0.005 - 1e-12);
    CHECK(p.y() <= 0.04 - 0.002 - 0.005 + 1e-12);
  }
}

TEST_CASE("coverage along a given direction and the psi that keeps the lateral axis across") {
  const ChartRegion region = scan_plan_test::rectangleRegion();
  PatternSpec spec;
  spec.aperture_m = 0.01;
  spec.overlap = 0.0;
  // Lines along s2 (across the 80 mm side): ceil(80 / 10) = 8.
  const ScanPattern along_s2 = planCoverage(region, spec, M_PI / 2.0);
  CHECK(along_s2.lines == 8);
  CHECK(along_s2.direction_rad == Approx(M_PI / 2.0));
  requireInRegion(region, along_s2);
  for (double direction : {0.0, 0.3, M_PI / 2.0, 2.5}) {
    const double psi = psiAcrossLines(direction);
    // The lateral axis at chart angle -psi is across the lines.
    const Vec2 lateral(std::cos(-psi), std::sin(-psi));
    CHECK(std::abs(lateral.dot(Vec2(std::cos(direction), std::sin(direction)))) < 1e-12);
    CHECK(lineDirectionForPsi(psi) == Approx(direction).margin(1e-12));
    CHECK(lineDirectionForPsi(psi + M_PI) == Approx(direction).margin(1e-12));
  }
}
