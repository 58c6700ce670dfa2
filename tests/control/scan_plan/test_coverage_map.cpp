// CoverageMap against an independent brute force (a slab test of each cell centre against the
// moving rectangle), the trajectory form (addPose sweeps between samples), and the run folder's
// coverage.pgm / coverage.json read back.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <catch2/catch.hpp>

#include "control/scan_plan/coverage_map.hpp"
#include "scan_plan_regions.hpp"

using namespace ius::scan_plan;
using scan_plan_test::Vec2;

namespace {

struct Stroke {
  Vec2 a, b;
  double half_width, half_length, yaw;
};

// Is p under the rectangle (half sizes, lateral axis at yaw) at some point of its straight move
// from a to b? The t-intervals where each local coordinate is within its half size, intersected.
bool underStroke(const Stroke& s, const Vec2& p) {
  const Vec2 lateral(std::cos(s.yaw), std::sin(s.yaw)), elevation(-lateral.y(), lateral.x());
  const Vec2 rel = p - s.a, move = s.b - s.a;
  double lo = 0.0, hi = 1.0;
  const auto slab = [&](double position, double velocity, double half) {
    if (std::abs(velocity) < 1e-15) {
      if (std::abs(position) > half) hi = -1.0;
      return;
    }
    double t0 = (position - half) / velocity, t1 = (position + half) / velocity;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  };
  slab(rel.dot(lateral), move.dot(lateral), s.half_width);
  slab(rel.dot(elevation), move.dot(elevation), s.half_length);
  return lo <= hi;
}

}  // namespace

TEST_CASE("coverage map matches a brute force footprint check on random strokes") {
  const ChartRegion region = scan_plan_test::hexagonRegion();
  CoverageMap map(region, 0.0007);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> position(-0.05, 0.06), size(0.001, 0.02), yaw(-M_PI, M_PI),
      length(0.0, 0.03);
  std::vector<Stroke> strokes;
  for (int k = 0; k < 12; ++k) {
    Stroke s;
    s.a = Vec2(position(rng), position(rng) - 0.02);
    const double heading = yaw(rng);
    s.b = s.a + length(rng) * Vec2(std::cos(heading), std::sin(heading));
    s.half_width = size(rng);
    s.half_length = size(rng);
    s.yaw = yaw(rng);
    strokes.push_back(s);
    map.sweep(s.a, s.b, s.half_width, s.half_length, s.yaw);
  }
  // Every cell: the map against the brute force, and inside against the region.
  std::size_t inside = 0, swept_inside = 0, mismatches = 0, swept_cells = 0;
  for (int row = 0; row < map.height(); ++row) {
    for (int column = 0; column < map.width(); ++column) {
      const Vec2 centre = map.cellCentre(column, row);
      bool reference = false;
      for (const Stroke& s : strokes) reference = reference || underStroke(s, centre);
      mismatches += reference != map.swept(column, row);
      swept_cells += reference;
      CHECK(map.inside(column, row) == region.contains(centre));
      inside += region.contains(centre);
      swept_inside += region.contains(centre) && reference;
    }
  }
  INFO(swept_cells << " of " << map.width() * map.height() << " cells under a stroke");
  CHECK(swept_cells > 500);
  CHECK(mismatches == 0);
  CHECK(map.cellsInside() == inside);
  CHECK(map.coveragePct() == Approx(100.0 * swept_inside / inside));
  // The analytic area: cells inside times the cell area is the hexagon's area to within the
  // boundary's cells.
  CHECK(inside * 0.0007 * 0.0007 == Approx(region.area()).epsilon(0.01));

  // Random samples (not cell centres) under one stroke: the cell holding each is swept.
  const Stroke& s = strokes.front();
  std::uniform_real_distribution<double> unit(-1.0, 1.0), t(0.0, 1.0);
  CoverageMap one(region, 0.0007);
  one.sweep(s.a, s.b, s.half_width, s.half_length, s.yaw);
  const Vec2 lateral(std::cos(s.yaw), std::sin(s.yaw)), elevation(-lateral.y(), lateral.x());
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    // A point well inside the moving footprint: its whole cell's centre is then under it too.
    const Vec2 p = s.a + t(rng) * (s.b - s.a) +
                   unit(rng) * std::max(0.0, s.half_width - 0.001) * lateral +
                   unit(rng) * std::max(0.0, s.half_length - 0.001) * elevation;
    const Vec2 cell = (p - one.origin()) / one.cellM();
    const int column = static_cast<int>(std::floor(cell.x())),
              row = static_cast<int>(std::floor(cell.y()));
    if (column < 0 || row < 0 || column >= one.width() || row >= one.height()) continue;
    ++checked;
    CHECK(one.swept(column, row) == underStroke(s, one.cellCentre(column, row)));
  }
  CHECK(checked > 0);
}

TEST_CASE("coverage map trajectory sweeps the quad between samples") {
  const ChartRegion region = ChartRegion::rectangle(0.0, 0.0, 0.1, 0.04);
  ProbeFootprint footprint{0.019, 0.006};
  // Two samples 60 mm apart: the whole strip between them, as one straight sweep.
  CoverageMap sparse(region, 0.0005, footprint);
  sparse.addPose(0.02, 0.02, M_PI / 2.0);
  sparse.addPose(0.08, 0.02, M_PI / 2.0);
  CoverageMap straight(region, 0.0005, footprint);
  straight.sweep(Vec2(0.02, 0.02), Vec2(0.08, 0.02), 0.019, 0.006, M_PI / 2.0);
  CHECK(sparse.image() == straight.image());
  // 72 mm x 38 mm of 100 x 40 mm.
  CHECK(sparse.coveragePct() == Approx(100.0 * 0.072 * 0.038 / (0.1 * 0.04)).margin(0.5));
  // A lift-off between strokes: nothing swept across the gap.
  CoverageMap gap(region, 0.0005, footprint);
  gap.addPose(0.01, 0.02, M_PI / 2.0);
  gap.addPose(0.02, 0.02, M_PI / 2.0);
  gap.endStroke();
  gap.addPose(0.08, 0.02, M_PI / 2.0);
  gap.addPose(0.09, 0.02, M_PI / 2.0);
  CHECK_FALSE(gap.swept(100, 40));  // (0.05, 0.02)
  CHECK(gap.swept(30, 40));         // (0.015, 0.02)
  CHECK(gap.coveragePct() == Approx(100.0 * 2 * 0.022 * 0.038 / (0.1 * 0.04)).margin(0.5));
  // A dense trajectory gives the same as the sparse one.
  CoverageMap dense(region, 0.0005, footprint);
  for (int k = 0; k <= 6000; ++k) dense.addPose(0.02 + 0.06 * k / 6000.0, 0.02, M_PI / 2.0);
  CHECK(dense.image() == straight.image());
}

TEST_CASE("coverage map writes the run folder pgm and json") {
  const ChartRegion region = scan_plan_test::lShapeRegion();
  CoverageMap map(region, 0.001);
  map.sweep(Vec2(0.0, 0.0), Vec2(0.0, 0.0), 0.01, 0.01, 0.0);  // the corner (0, 0)
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ius_coverage_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  map.writePgm((dir / "coverage.pgm").string());
  map.writeJson((dir / "coverage.json").string());

  std::ifstream pgm(dir / "coverage.pgm", std::ios::binary);
  std::string magic;
  int width = 0, height = 0, maxval = 0;
  pgm >> magic >> width >> height >> maxval;
  pgm.get();
  CHECK(magic == "P5");
  CHECK(width == 80);
  CHECK(height == 80);
  CHECK(maxval == 255);
  std::vector<unsigned char> pixels(static_cast<std::size_t>(width) * height);
  pgm.read(reinterpret_cast<char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
  REQUIRE(pgm.gcount() == static_cast<std::streamsize>(pixels.size()));
  const auto at = [&](int column, int row) { return pixels[row * width + column]; };
  CHECK(at(0, 0) == 255);   // row 0 = smallest s2: the swept corner (0, 0)
  CHECK(at(79, 0) == 128);  // (0.08, 0): in the foot, not swept
  CHECK(at(79, 79) == 0);   // (0.08, 0.08): in the notch, outside
  CHECK(at(5, 79) == 128);  // (0, 0.08): top of the upright
  for (unsigned char p : pixels) CHECK((p == 0 || p == 128 || p == 255));

  std::ifstream json_file(dir / "coverage.json");
  const std::string json((std::istreambuf_iterator<char>(json_file)), {});
  CHECK_THAT(json, Catch::StartsWith("{\"region\": [[0, 0], [0.08, 0], "));
  CHECK_THAT(json, Catch::Contains("\"origin\": [0, 0]"));
  CHECK_THAT(json, Catch::Contains("\"spacing_m\": 0.001"));
  CHECK_THAT(json, Catch::Contains("\"width\": 80, \"height\": 80"));
  char expected[64];
  std::snprintf(expected, sizeof expected, "\"coverage_pct\": %.6g}", map.coveragePct());
  CHECK_THAT(json, Catch::Contains(expected));
  // 10 x 10 mm of the 3900 mm^2 region.
  CHECK(map.coveragePct() == Approx(100.0 * 1e-4 / 3.9e-3).margin(0.2));
  std::filesystem::remove_all(dir);
}

TEST_CASE("coverage map refuses a bad cell size naming it") {
  CHECK_THROWS_WITH(CoverageMap(scan_plan_test::rectangleRegion(), 0.0),
                    Catch::Contains("cell_m = 0"));
  CHECK_THROWS_WITH(CoverageMap(scan_plan_test::rectangleRegion(), 1e-6),
                    Catch::Contains("more than 4096 x 4096"));
}
