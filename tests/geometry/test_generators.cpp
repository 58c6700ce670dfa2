#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "geometry/brain_dome.hpp"
#include "geometry/mesh_generators.hpp"
#include "geometry/ring_disk.hpp"
#include "mesh_test_helpers.hpp"

using namespace ius::geometry;
using ius::geometry::test::boundaryEdgeCount;
using ius::geometry::test::edgeUse;
using ius::geometry::test::faceNormal;

TEST_CASE("plane: size, count, orientation") {
  PlaneParams params;
  params.size_x = 0.3;
  params.size_y = 0.1;
  params.divisions_x = 12;
  params.divisions_y = 5;
  const TriangleMesh mesh = makePlane(params);
  REQUIRE_FALSE(validateMesh(mesh).has_value());
  CHECK(mesh.triangles.size() == 2u * 12u * 5u);
  CHECK(surfaceArea(mesh) == Approx(0.03));
  for (const auto& t : mesh.triangles) CHECK(faceNormal(mesh, t).z() == Approx(1.0));
  CHECK(boundaryEdgeCount(mesh) == 2 * (12 + 5));
}

TEST_CASE("ring disk: counts, manifold, one boundary loop, counter-clockwise") {
  for (int rings : {1, 2, 7, 22}) {
    const TriangleMesh mesh = makeRingDisk(rings, [](double f) { return f; });
    REQUIRE_FALSE(validateMesh(mesh).has_value());
    CHECK(mesh.triangles.size() == static_cast<std::size_t>(6 * rings * rings));
    CHECK(mesh.vertices.size() == static_cast<std::size_t>(1 + 3 * rings * (rings + 1)));
    for (const auto& [edge, n] : edgeUse(mesh)) REQUIRE(n <= 2);
    CHECK(boundaryEdgeCount(mesh) == 6 * rings);
    for (const auto& t : mesh.triangles) REQUIRE(faceNormal(mesh, t).z() > 0.99);
    const int sides = 6 * rings;
    CHECK(surfaceArea(mesh) == Approx(0.5 * sides * std::sin(2 * std::numbers::pi / sides)));
  }
  CHECK(ringsForTriangleCount(100'000) == 130);
  CHECK(6 * 129 * 129 < 100'000);
}

TEST_CASE("sphere cap: on the sphere, outward, area of the cap") {
  SphereCapParams params;
  params.radius = 0.08;
  params.cap_angle = 0.9;
  params.rings = 24;
  const TriangleMesh mesh = makeSphereCap(params);
  REQUIRE_FALSE(validateMesh(mesh).has_value());
  double max_polar = 0.0;
  for (const auto& v : mesh.vertices) {
    CHECK(v.norm() == Approx(0.08).epsilon(1e-12));
    max_polar = std::max(max_polar, std::acos(v.z() / v.norm()));
  }
  CHECK(max_polar == Approx(0.9).epsilon(1e-9));
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d centroid = (mesh.vertices[static_cast<std::size_t>(t[0])] +
                                      mesh.vertices[static_cast<std::size_t>(t[1])] +
                                      mesh.vertices[static_cast<std::size_t>(t[2])]) /
                                     3.0;
    REQUIRE(faceNormal(mesh, t).dot(centroid.normalized()) > 0.99);
  }
  const double exact_area = 2 * std::numbers::pi * 0.08 * 0.08 * (1 - std::cos(0.9));
  CHECK(surfaceArea(mesh) == Approx(exact_area).epsilon(0.01));
}

TEST_CASE("brain dome: footprint, height, rim, folds, outward normals") {
  BrainDomeParams params;
  params.rings = 30;
  const BrainDome dome(params);
  const TriangleMesh mesh = dome.mesh();
  REQUIRE_FALSE(validateMesh(mesh).has_value());
  CHECK(mesh.triangles.size() == 6u * 30u * 30u);
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    // Every vertex samples the analytic surface.
    REQUIRE(v.z() == Approx(dome.height(v.x(), v.y())).margin(1e-12));
  }
  CHECK(hi.x() == Approx(0.08).epsilon(1e-9));
  CHECK(lo.x() == Approx(-0.08).epsilon(1e-9));
  CHECK(hi.y() == Approx(0.065).epsilon(1e-9));
  CHECK(lo.z() == Approx(0.0).margin(1e-12));
  CHECK(hi.z() <= 0.06 + 1e-12);
  CHECK(hi.z() > 0.06 - params.sulcus_depth);
  CHECK(dome.baseHeight(0, 0) == Approx(0.06));
  CHECK(dome.baseHeight(0.08, 0) == Approx(0.0).margin(1e-12));
  CHECK(std::isnan(dome.height(0.081, 0)));
  // Open at the bottom: the boundary is exactly the rim ring, on z = 0.
  CHECK(boundaryEdgeCount(mesh) == 6 * 30);
  // Height field with counter-clockwise triangles from above: every normal points up and out.
  for (const auto& t : mesh.triangles) REQUIRE(faceNormal(mesh, t).z() > 0.0);
  // Folds span crowns to fundi (sampled inside the taper-free region).
  double min_offset = 0.0, max_offset = -1.0;
  for (int i = -40; i <= 40; ++i) {
    for (int j = -40; j <= 40; ++j) {
      const double x = 0.06 * i / 40.0, y = 0.045 * j / 40.0;
      if (dome.footprintRadius(x, y) > 0.8) continue;
      const double offset = dome.foldOffset(x, y);
      min_offset = std::min(min_offset, offset);
      max_offset = std::max(max_offset, offset);
    }
  }
  CHECK(min_offset < -0.9 * params.sulcus_depth);
  CHECK(min_offset >= -params.sulcus_depth - 1e-15);
  CHECK(max_offset > -0.05 * params.sulcus_depth);
}

TEST_CASE("brain dome is deterministic for a seed and differs between seeds") {
  BrainDomeParams params;
  params.rings = 10;
  const TriangleMesh a = makeBrainDome(params);
  const TriangleMesh b = makeBrainDome(params);
  params.seed = 2;
  const TriangleMesh c = makeBrainDome(params);
  REQUIRE(a.vertices.size() == c.vertices.size());
  double max_same = 0.0, max_other = 0.0;
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    max_same = std::max(max_same, (a.vertices[i] - b.vertices[i]).norm());
    max_other = std::max(max_other, (a.vertices[i] - c.vertices[i]).norm());
  }
  CHECK(max_same == 0.0);
  CHECK(max_other > 1e-3);
}

TEST_CASE("a smooth dome (no sulci) is the ellipsoidal cap") {
  BrainDomeParams params;
  params.sulcus_depth = 0.0;
  params.rings = 12;
  const BrainDome dome(params);
  const double u = params.cap_cut;
  const double c = params.height / (1 - u);
  const double a = 0.08 / std::sqrt(1 - u * u), b = 0.065 / std::sqrt(1 - u * u);
  for (const auto& v : dome.mesh().vertices) {
    const double x = v.x() / a, y = v.y() / b, z = (v.z() + u * c) / c;
    REQUIRE(x * x + y * y + z * z == Approx(1.0).epsilon(1e-12));
  }
}
