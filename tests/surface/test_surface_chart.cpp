#include <catch2/catch.hpp>
#include <cmath>

#include "control/surface/surface_model.hpp"
#include "geometry/brain_dome.hpp"
#include "geometry/mesh_generators.hpp"
#include "geometry/mesh_perturbation.hpp"

using namespace ius;

namespace {
Eigen::Vector3d centroid(const geometry::TriangleMesh& mesh, int t) {
  const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
  return (mesh.vertices[static_cast<std::size_t>(tri[0])] +
          mesh.vertices[static_cast<std::size_t>(tri[1])] +
          mesh.vertices[static_cast<std::size_t>(tri[2])]) /
         3.0;
}

struct ChartQuality {
  double fraction_within = 0.0;  // area fraction with singular values in [lo, hi]
  int flipped = 0;
};

// Over the triangles whose centroid is within `radius` of `centre`.
ChartQuality chartQuality(const surface::SurfaceModel& model, const Eigen::Vector3d& centre,
                          double radius, double lo, double hi) {
  double inside = 0.0, total = 0.0;
  ChartQuality quality;
  for (int t = 0; t < static_cast<int>(model.mesh.triangles.size()); ++t) {
    const auto d = surface::chartDistortion(model.mesh, model.chart.s, t);
    quality.flipped += d.flipped;
    if ((centroid(model.mesh, t) - centre).norm() > radius) continue;
    const double area = 0.5 * geometry::triangleDoubleArea(model.mesh, t);
    total += area;
    if (d.sigma_min >= lo && d.sigma_max <= hi && !d.flipped) inside += area;
  }
  quality.fraction_within = inside / total;
  return quality;
}
}  // namespace

TEST_CASE("chart of a plane is the exact isometry placed by origin and direction") {
  geometry::PlaneParams plane;
  plane.divisions_x = 15;
  plane.divisions_y = 11;
  surface::SurfaceBuildParams params;
  params.chart.origin = Eigen::Vector3d(0.013, -0.021, 0.004);  // off the plane: snapped
  params.chart.s1_direction = Eigen::Vector3d(1, 1, 0.3);       // projected on the plane
  const auto result = surface::buildSurfaceModel(geometry::makePlane(plane), params);
  INFO(result.error);
  REQUIRE(result.ok());
  const auto& model = *result.model;
  const Eigen::Vector2d o(0.013, -0.021);
  const Eigen::Vector2d e1 = Eigen::Vector2d(1, 1).normalized();
  const Eigen::Vector2d e2(-e1.y(), e1.x());
  for (std::size_t i = 0; i < model.mesh.vertices.size(); ++i) {
    const Eigen::Vector2d d = model.mesh.vertices[i].head<2>() - o;
    REQUIRE(model.chart.s[i].x() == Approx(d.dot(e1)).margin(1e-9));
    REQUIRE(model.chart.s[i].y() == Approx(d.dot(e2)).margin(1e-9));
    REQUIRE((model.chart.direction1[i].head<2>() - e1).norm() < 1e-9);
    REQUIRE((model.chart.direction2[i].head<2>() - e2).norm() < 1e-9);
  }
  for (int t = 0; t < static_cast<int>(model.mesh.triangles.size()); ++t) {
    const auto d = surface::chartDistortion(model.mesh, model.chart.s, t);
    REQUIRE(d.sigma_min == Approx(1.0).margin(1e-9));
    REQUIRE(d.sigma_max == Approx(1.0).margin(1e-9));
    REQUIRE_FALSE(d.flipped);
  }
}

TEST_CASE("chart of a sphere cap is near-isometric and measures geodesic distance") {
  geometry::SphereCapParams cap;
  cap.radius = 0.1;
  cap.cap_angle = 0.5;
  cap.rings = 16;
  surface::SurfaceBuildParams params;
  params.chart.origin = Eigen::Vector3d(0, 0, 0.1);
  const auto result = surface::buildSurfaceModel(geometry::makeSphereCap(cap), params);
  INFO(result.error);
  REQUIRE(result.ok());
  const auto& model = *result.model;
  const ChartQuality quality = chartQuality(model, params.chart.origin, 1.0, 0.95, 1.05);
  CHECK(quality.flipped == 0);
  CHECK(quality.fraction_within == 1.0);
  // |s| approximates the geodesic distance from the pole, R * polar angle, within 3%.
  for (std::size_t i = 1; i < model.mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = model.mesh.vertices[i];
    const double geodesic = 0.1 * std::acos(std::clamp(v.z() / 0.1, -1.0, 1.0));
    REQUIRE(model.chart.s[i].norm() == Approx(geodesic).epsilon(0.03));
  }
  // s1 runs along +x at the pole.
  CHECK(model.chart.direction1[0].x() == Approx(1.0).margin(1e-6));
}

TEST_CASE("chart of the brain dome: 95% of the scanning region within [0.9, 1.1], no flips") {
  geometry::BrainDomeParams dome;
  dome.rings = 22;  // 2904 triangles
  surface::SurfaceBuildParams params;
  params.chart.origin = Eigen::Vector3d(0, 0, 0.06);  // the top of the dome
  params.chart.focus_radius = 0.05;                   // scanning region: 5 cm around the top
  SECTION("clean mesh") {
    const auto result = surface::buildSurfaceModel(geometry::makeBrainDome(dome), params);
    INFO(result.error);
    REQUIRE(result.ok());
    const ChartQuality quality = chartQuality(*result.model, params.chart.origin, 0.05, 0.9, 1.1);
    CHECK(quality.flipped == 0);
    CHECK(result.model->chart.flipped_triangles == 0);
    CHECK(quality.fraction_within >= 0.95);
  }
  SECTION("noisy mesh with holes") {
    geometry::HoleParams holes;
    holes.count = 2;
    holes.radius = 0.008;
    const auto mesh =
        geometry::punchHoles(geometry::addNoise(geometry::makeBrainDome(dome), 0.0002, 5), holes);
    const auto result = surface::buildSurfaceModel(mesh, params);
    INFO(result.error);
    REQUIRE(result.ok());
    const ChartQuality quality = chartQuality(*result.model, params.chart.origin, 0.05, 0.9, 1.1);
    CHECK(quality.flipped == 0);
    CHECK(quality.fraction_within >= 0.95);
  }
}

TEST_CASE("the chart origin maps to s = 0") {
  geometry::BrainDomeParams dome;
  dome.rings = 12;
  surface::SurfaceBuildParams params;
  const auto mesh = geometry::makeBrainDome(dome);
  params.chart.origin = mesh.vertices[40];
  const auto result = surface::buildSurfaceModel(mesh, params);
  REQUIRE(result.ok());
  CHECK(result.model->chart.s[40].norm() < 1e-12);
}

TEST_CASE("bad chart parameters are rejected with a message") {
  surface::SurfaceBuildParams params;
  params.chart.origin.x() = std::nan("");
  auto result = surface::buildSurfaceModel(geometry::makePlane(), params);
  CHECK_FALSE(result.ok());
  CHECK(result.error == "chart: chart origin is not finite");
  params = {};
  params.chart.s1_direction = Eigen::Vector3d::UnitZ();  // normal to the plane
  result = surface::buildSurfaceModel(geometry::makePlane(), params);
  CHECK_FALSE(result.ok());
  CHECK(result.error.find("chart: ") == 0);
}
