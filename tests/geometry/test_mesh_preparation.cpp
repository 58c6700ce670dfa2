// Issue 14 items 2 to 4, the geometry side: welding a triangle soup (item 3), Loop subdivision
// (item 2: a coarse mesh becomes a smooth surface) and the unit check (item 4), on analytic
// meshes, the generated closed ellipsoid and the shipped real cortex.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <catch2/catch.hpp>

#include "geometry/brain_dome.hpp"
#include "geometry/loop_subdivision.hpp"
#include "geometry/mesh_generators.hpp"
#include "geometry/mesh_perturbation.hpp"
#include "geometry/mesh_plausibility.hpp"
#include "geometry/mesh_weld.hpp"
#include "geometry/ply_io.hpp"
#include "mesh_test_helpers.hpp"

using namespace ius::geometry;

namespace {

// Every triangle with its own three vertices, as an STL file stores it.
TriangleMesh soupOf(const TriangleMesh& mesh) {
  TriangleMesh soup;
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k)
      soup.vertices.push_back(mesh.vertices[static_cast<std::size_t>(tri[k])]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  return soup;
}

// Largest angle (rad) between the normals of two triangles sharing an edge.
double maxDihedral(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(t));
    }
  }
  double worst = 0.0;
  for (const auto& [edge, tris] : edges) {
    if (tris.size() != 2) continue;
    const Eigen::Vector3d n0 =
        test::faceNormal(mesh, mesh.triangles[static_cast<std::size_t>(tris[0])]);
    const Eigen::Vector3d n1 =
        test::faceNormal(mesh, mesh.triangles[static_cast<std::size_t>(tris[1])]);
    worst = std::max(worst, std::acos(std::clamp(n0.dot(n1), -1.0, 1.0)));
  }
  return worst;
}

bool cortexPath(const char* file, std::string& path) {
  path = std::string(IUS_CORTEX_DATA_DIR) + "/" + file;
  if (std::filesystem::exists(path)) return true;
  WARN("SKIPPED: the real cortex mesh " << path << " is not there (see data/cortex/README.md)");
  return false;
}

}  // namespace

TEST_CASE("weld: a soup of the dome becomes the dome, and the plausibility check passes it",
          "[geometry][weld]") {
  BrainDomeParams params;
  params.rings = 20;
  const TriangleMesh dome = BrainDome(params).mesh();
  TriangleMesh soup = soupOf(dome);
  MeshPlausibilityFigures figures;
  REQUIRE(checkPlausibility(soup, {}, &figures));  // refused as soup, boundary everywhere
  CHECK(figures.boundary_edges == figures.edges);
  const WeldReport report = weldVertices(soup, 1e-6);
  CHECK(report.merged_vertices == 3 * dome.triangles.size() - dome.vertices.size());
  CHECK(report.collapsed_triangles == 0);
  CHECK(report.duplicate_triangles == 0);
  REQUIRE(soup.vertices.size() == dome.vertices.size());
  CHECK(checkPlausibility(soup, {}, &figures) == std::nullopt);
  CHECK(figures.boundary_edges == static_cast<std::size_t>(test::boundaryEdgeCount(dome)));
  CHECK(figures.non_manifold_edges == 0);
  CHECK(figures.components == 1);
}

TEST_CASE("weld: vertices within the tolerance join, farther ones do not, collapsed triangles go",
          "[geometry][weld]") {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0},       {0.01, 0, 0},        {0, 0.01, 0}, {0.01 + 4e-6, 0, 0},
                   {0.01, 0.01, 0}, {0, 0.01 + 2e-5, 0}, {3e-6, 0, 0}};
  mesh.triangles = {{0, 1, 2}, {3, 4, 5}, {0, 6, 2}, {0, 1, 2}};
  const WeldReport report = weldVertices(mesh, 1e-5);
  CHECK(report.merged_vertices == 2);      // 3 -> 1 and 6 -> 0; 5 is 20 um away: kept
  CHECK(report.collapsed_triangles == 1);  // (0, 6, 2) became (0, 0, 2)
  CHECK(report.duplicate_triangles == 1);  // the second (0, 1, 2)
  CHECK(mesh.triangles.size() == 2);
  CHECK(mesh.vertices.size() == 5);
}

TEST_CASE("weld: the real cortex cap as an unwelded STL soup welds back to the cap",
          "[geometry][weld][cortex]") {
  std::string path;
  if (!cortexPath("cortex_cap.ply", path)) return;
  TriangleMesh cap;
  REQUIRE(readPly(path, cap) == std::nullopt);
  TriangleMesh soup = soupOf(cap);
  weldVertices(soup, 1e-5);  // the cap's shortest edge is 0.42 mm
  CHECK(soup.vertices.size() == cap.vertices.size());
  const MeshPlausibilityFigures welded = measurePlausibility(soup, Eigen::Vector3d::UnitZ());
  const MeshPlausibilityFigures original = measurePlausibility(cap, Eigen::Vector3d::UnitZ());
  CHECK(welded.boundary_edges == original.boundary_edges);  // the README's 1,778
  CHECK(welded.boundary_edges == 1778);
  CHECK(welded.non_manifold_edges == 0);
}

TEST_CASE("loop subdivision: a plane stays flat with its rim, a sphere cap gets smooth",
          "[geometry][subdivision]") {
  PlaneParams plane_params;
  plane_params.divisions_x = plane_params.divisions_y = 4;
  const TriangleMesh plane = makePlane(plane_params);
  const TriangleMesh fine = loopSubdivide(plane);
  CHECK(fine.triangles.size() == 4 * plane.triangles.size());
  CHECK(validateMesh(fine) == std::nullopt);
  double max_z = 0.0, max_x = 0.0;
  for (const auto& v : fine.vertices) {
    max_z = std::max(max_z, std::abs(v.z()));
    max_x = std::max(max_x, std::abs(v.x()));
  }
  CHECK(max_z == 0.0);
  CHECK(max_x == Approx(0.1));  // the boundary rule keeps the rim's corners and straight edges
  CHECK(test::boundaryEdgeCount(fine) == 2 * test::boundaryEdgeCount(plane));

  // A coarse cap (about 6 mm facets on a 4 cm radius): each level halves the facets and the
  // angle between neighbouring faces. Loop is approximating: the surface shrinks towards the
  // centre by about 0.3 x edge^2 / radius (0.3 mm here), never outwards.
  SphereCapParams cap_params;
  cap_params.radius = 0.04;
  cap_params.cap_angle = 1.0;
  cap_params.rings = 7;
  TriangleMesh mesh = makeSphereCap(cap_params);
  double dihedral = maxDihedral(mesh);
  const double coarse_edge = meanEdgeLength(mesh);
  int levels = 0;
  mesh = subdivideToEdgeLength(mesh, 0.25 * coarse_edge + 1e-9, 3, 1'000'000, &levels);
  CHECK(levels == 2);
  CHECK(meanEdgeLength(mesh) <= 0.3 * coarse_edge);
  CHECK(maxDihedral(mesh) < 0.35 * dihedral);
  double worst_inside = 0.0, worst_outside = 0.0;
  for (const auto& v : mesh.vertices) {
    worst_inside = std::max(worst_inside, 0.04 - v.norm());
    worst_outside = std::max(worst_outside, v.norm() - 0.04);
  }
  CHECK(worst_inside < 0.4e-3);
  CHECK(worst_outside < 1e-9);
  const MeshPlausibilityFigures f = measurePlausibility(mesh, Eigen::Vector3d::UnitZ());
  CHECK(f.inconsistent_edges == 0);  // the winding is kept
  CHECK(f.non_manifold_edges == 0);
}

TEST_CASE("loop subdivision: the closed ellipsoid stays closed and outward",
          "[geometry][subdivision]") {
  EllipsoidParams params;
  params.rings = 10;
  params.segments = 20;
  const TriangleMesh ellipsoid = makeEllipsoid(params);
  REQUIRE(validateMesh(ellipsoid) == std::nullopt);
  CHECK(test::boundaryEdgeCount(ellipsoid) == 0);
  const TriangleMesh fine = loopSubdivide(ellipsoid);
  CHECK(test::boundaryEdgeCount(fine) == 0);
  // Euler characteristic 2 before and after.
  CHECK(static_cast<long>(fine.vertices.size()) - static_cast<long>(test::edgeUse(fine).size()) +
            static_cast<long>(fine.triangles.size()) ==
        2);
  double volume = 0.0;
  for (const auto& t : fine.triangles) {
    volume += fine.vertices[static_cast<std::size_t>(t[0])].dot(
                  fine.vertices[static_cast<std::size_t>(t[1])].cross(
                      fine.vertices[static_cast<std::size_t>(t[2])])) /
              6.0;
  }
  const double exact = 4.0 / 3.0 * M_PI * params.semi_axes.prod();
  CHECK(volume > 0.9 * exact);  // positive: still outward; Loop shrinks a little
  CHECK(volume < exact);
}

TEST_CASE("units: a brain in millimetres centred on the origin is named as millimetres",
          "[geometry][units][cortex]") {
  CHECK(likelyUnitError(166.0, 0.04, 0.5) == "likely millimetres: x 0.001 gives 0.166 m");
  CHECK_THAT(likelyUnitError(6.6, 0.04, 0.5), Catch::StartsWith("likely centimetres"));
  CHECK(likelyUnitError(0.2, 0.04, 0.5).find("millimetres") == std::string::npos);
  CHECK_THAT(likelyUnitError(0.000166, 0.04, 0.5), Catch::StartsWith("likely metres scaled"));
  std::string path;
  if (!cortexPath("cortex_hemisphere.ply", path)) return;
  TriangleMesh brain;
  REQUIRE(readPly(path, brain) == std::nullopt);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : brain.vertices) centre += v / static_cast<double>(brain.vertices.size());
  for (auto& v : brain.vertices) v = (v - centre) * 1000.0;  // as a lab's mm file, centred
  REQUIRE(validateMesh(brain) == std::nullopt);              // the numbers are usable ...
  const auto refused = checkPlausibility(brain);             // ... the size is not
  REQUIRE(refused);
  CHECK_THAT(*refused, Catch::Contains("huge") && Catch::Contains("likely millimetres"));
}
