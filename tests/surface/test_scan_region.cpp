// Issue 14 items 1 and 3: the chart and the orientation field are built only over the region
// to be scanned. A closed mesh (the generated ellipsoid, the real closed cortex hemisphere) is
// cut to the part facing the probe; a second sheet is left out; what still cannot be charted
// is refused with a message; the field moves exactly with the mesh under a rigid motion; and a
// triangle soup of the real cap, welded with the board's tolerance, is the cap again (no chart
// jumps between copies of a vertex, no wrong distance sign).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include "board/board.hpp"
#include "control/surface/board_build_params.hpp"
#include "control/surface/closest_point.hpp"
#include "control/surface/scan_region.hpp"
#include "control/surface/surface_model.hpp"
#include "geometry/mesh_generators.hpp"
#include "geometry/ply_io.hpp"

using namespace ius;
using Eigen::Vector3d;

namespace {

double angleDeg(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

Vector3d topVertex(const geometry::TriangleMesh& mesh) {
  Vector3d top = mesh.vertices.front();
  for (const Vector3d& v : mesh.vertices) {
    if (v.z() > top.z()) top = v;
  }
  return top;
}

// The board's preparation (board.hpp Scan defaults) around `origin`.
surface::SurfaceBuildParams boardParams(const Vector3d& origin) {
  return surface::buildParamsFromBoard(board::Board{}, origin);
}

bool readCortex(const char* file, geometry::TriangleMesh& mesh) {
  const std::string path = std::string(IUS_CORTEX_DATA_DIR) + "/" + file;
  if (!std::filesystem::exists(path)) {
    WARN("SKIPPED: the real cortex mesh " << path << " is not there (see data/cortex/README.md)");
    return false;
  }
  REQUIRE(geometry::readPly(path, mesh) == std::nullopt);
  return true;
}

struct FieldQuality {
  int flipped = 0;
  double off_fraction =
      0.0;  // of the region's vertices near the origin, > 20 deg off their own normal
};

FieldQuality fieldQuality(const surface::SurfaceModel& model, const Vector3d& origin,
                          double radius) {
  FieldQuality q;
  q.flipped = model.chart.flipped_triangles;
  int near = 0, off = 0;
  for (std::size_t v = 0; v < model.mesh.vertices.size(); ++v) {
    if ((model.mesh.vertices[v] - origin).norm() > radius) continue;
    ++near;
    off += angleDeg(model.orientation_normals[v], model.vertex_normals[v]) > 20.0;
  }
  q.off_fraction = near > 0 ? static_cast<double>(off) / near : 1.0;
  return q;
}

// The field and the chart after a rigid motion (R, t) of the mesh and of the chart's placement
// against the field before it: each normal must be R times the old one, s unchanged.
void checkRigidInvariance(const geometry::TriangleMesh& mesh, const Vector3d& origin) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Vector3d translation(0.41, -0.27, 0.18);
  geometry::TriangleMesh moved = mesh;
  for (Vector3d& v : moved.vertices) v = rotation * v + translation;
  surface::SurfaceBuildParams params = boardParams(rotation * origin + translation);
  params.chart.s1_direction = rotation * params.chart.s1_direction;
  params.region_facing = rotation * Vector3d::UnitZ();
  surface::SurfaceBuildParams unmoved = boardParams(origin);
  unmoved.region_facing = Vector3d::UnitZ();
  const surface::SurfaceBuildResult reference = surface::buildSurfaceModel(mesh, unmoved);
  const surface::SurfaceBuildResult after = surface::buildSurfaceModel(moved, params);
  INFO(after.error);
  REQUIRE(reference.ok());
  REQUIRE(after.ok());
  REQUIRE(after.model->mesh.vertices.size() == reference.model->mesh.vertices.size());
  double worst_deg = 0.0, worst_s = 0.0;
  for (std::size_t v = 0; v < reference.model->mesh.vertices.size(); ++v) {
    worst_deg = std::max(worst_deg, angleDeg(rotation * reference.model->orientation_normals[v],
                                             after.model->orientation_normals[v]));
    worst_s = std::max(worst_s, (reference.model->chart.s[v] - after.model->chart.s[v]).norm());
  }
  std::cout << "[scan region] rigid motion: field differs by at most " << worst_deg
            << " deg, chart by " << worst_s * 1e6 << " um\n";
  CHECK(worst_deg < 1e-3);
  CHECK(worst_s < 1e-7);
}

}  // namespace

TEST_CASE("scan region: a closed ellipsoid without a region is refused, with one it is charted",
          "[surface][region]") {
  const geometry::TriangleMesh ellipsoid = geometry::makeEllipsoid({});
  const Vector3d top = topVertex(ellipsoid);
  surface::SurfaceBuildParams whole;
  whole.chart.origin = top;
  whole.orientation_smoothing_m = 0.006;
  const surface::SurfaceBuildResult refused = surface::buildSurfaceModel(ellipsoid, whole);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error, Catch::Contains("no facing direction") && Catch::Contains("closed"));

  const surface::SurfaceBuildResult built = surface::buildSurfaceModel(ellipsoid, boardParams(top));
  INFO(built.error);
  REQUIRE(built.ok());
  const auto& model = *built.model;
  CHECK(model.preparation.region_dropped > ellipsoid.triangles.size() / 3);  // the far side is gone
  CHECK(model.preparation.boundary_edges > 0);
  CHECK(angleDeg(model.preparation.facing, Vector3d::UnitZ()) < 1.0);
  const FieldQuality q = fieldQuality(model, top, 0.04);
  CHECK(q.flipped == 0);
  CHECK(q.off_fraction == 0.0);
  // The far side was cut away: every region triangle faces up.
  for (const Vector3d& n : model.face_normals) REQUIRE(n.z() >= -1e-9);
  checkRigidInvariance(ellipsoid, top);
}

TEST_CASE("scan region: a second sheet above the surface is left out", "[surface][region]") {
  geometry::PlaneParams plane;
  plane.size_x = plane.size_y = 0.12;
  plane.divisions_x = plane.divisions_y = 24;
  geometry::TriangleMesh two = geometry::makePlane(plane);
  const geometry::TriangleMesh lid = two;
  const int offset = static_cast<int>(two.vertices.size());
  for (const Vector3d& v : lid.vertices) two.vertices.push_back(v + Vector3d(0, 0, 0.01));
  for (const Eigen::Vector3i& t : lid.triangles)
    two.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  surface::SurfaceBuildParams params = boardParams(Vector3d(0, 0, 0.001));
  params.smooth_max_edge_m = 0.0;  // compare triangle for triangle
  const surface::SurfaceBuildResult built = surface::buildSurfaceModel(two, params);
  INFO(built.error);
  REQUIRE(built.ok());
  CHECK(built.model->mesh.triangles.size() == lid.triangles.size());
  for (const Vector3d& v : built.model->mesh.vertices) REQUIRE(v.z() == 0.0);
}

TEST_CASE("scan region: what cannot be charted is refused with a message", "[surface][region]") {
  // An open tube (both ends open, so not closed: the old guard against a zero mean normal never
  // fired on it) has no facing direction when nothing cuts it.
  geometry::TriangleMesh tube;
  const int segments = 48, rings = 16;
  for (int r = 0; r <= rings; ++r) {
    for (int k = 0; k < segments; ++k) {
      const double phi = 2.0 * M_PI * k / segments;
      tube.vertices.emplace_back(0.02 * std::cos(phi), 0.02 * std::sin(phi), 0.08 * r / rings);
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int k = 0; k < segments; ++k) {
      const int a = r * segments + k, b = r * segments + (k + 1) % segments;
      tube.triangles.emplace_back(a, b, b + segments);
      tube.triangles.emplace_back(a, b + segments, a + segments);
    }
  }
  surface::SurfaceBuildParams whole;
  whole.chart.origin = Vector3d(0.02, 0.0, 0.04);
  const surface::SurfaceBuildResult refused = surface::buildSurfaceModel(tube, whole);
  REQUIRE_FALSE(refused.ok());
  CHECK_THAT(refused.error, Catch::Contains("no facing direction"));
  // Facing away from the given direction at the origin: named with the angle.
  surface::SurfaceBuildParams away = boardParams(Vector3d(0.02, 0.0, 0.04));
  away.region_facing = Vector3d(-1.0, 0.0, 0.0);
  const surface::SurfaceBuildResult facing_away = surface::buildSurfaceModel(tube, away);
  REQUIRE_FALSE(facing_away.ok());
  CHECK_THAT(facing_away.error, Catch::Contains("deg away from the facing direction"));
  // The board's region (the side facing +x) is charted.
  surface::SurfaceBuildParams side = boardParams(Vector3d(0.02, 0.0, 0.04));
  side.region_facing = Vector3d::UnitX();
  const surface::SurfaceBuildResult built = surface::buildSurfaceModel(tube, side);
  INFO(built.error);
  REQUIRE(built.ok());
  CHECK(built.model->chart.flipped_triangles == 0);
}

TEST_CASE("scan region: the real closed cortex hemisphere is cut to its top and charted",
          "[surface][region][cortex]") {
  geometry::TriangleMesh hemisphere;
  if (!readCortex("cortex_hemisphere.ply", hemisphere)) return;
  const Vector3d top = topVertex(hemisphere);
  // The figures without a region: the chart along the mean normal of a closed surface.
  surface::SurfaceBuildParams whole;
  whole.chart.origin = top;
  CHECK_FALSE(surface::buildSurfaceModel(hemisphere, whole).ok());

  const surface::SurfaceBuildResult built =
      surface::buildSurfaceModel(hemisphere, boardParams(top));
  INFO(built.error);
  REQUIRE(built.ok());
  const FieldQuality q = fieldQuality(*built.model, top, 0.04);
  // The reference: the same cortex's open dorsal cap (cut by its README's rule), whose field
  // mixes no opposite sides. Sulcal walls are steep, so many vertices are > 20 deg off the
  // smoothed field on either; the closed mesh must not be worse than the open cap.
  geometry::TriangleMesh cap;
  REQUIRE(readCortex("cortex_cap.ply", cap));
  const surface::SurfaceBuildResult open = surface::buildSurfaceModel(cap, boardParams(top));
  REQUIRE(open.ok());
  const FieldQuality reference = fieldQuality(*open.model, top, 0.04);
  int opposite = 0;
  for (std::size_t v = 0; v < built.model->mesh.vertices.size(); ++v) {
    opposite += built.model->orientation_normals[v].dot(built.model->preparation.facing) < 0.0 &&
                (built.model->mesh.vertices[v] - top).norm() < 0.02;
  }
  std::cout << "[scan region] cortex hemisphere: " << built.model->mesh.triangles.size() << " of "
            << hemisphere.triangles.size() << " triangles in the region, " << q.flipped
            << " flipped, " << 100.0 * q.off_fraction
            << "% of the vertices within 4 cm more than 20 deg off their own normal (open cap: "
            << 100.0 * reference.off_fraction << "%), " << opposite
            << " field normals facing away from the region within 2 cm of the top\n";
  CHECK(q.flipped <= static_cast<int>(built.model->mesh.triangles.size() / 1000));
  CHECK(q.off_fraction <= reference.off_fraction + 0.02);
  CHECK(opposite == 0);
  checkRigidInvariance(hemisphere, top);
}

TEST_CASE("scan region: the real cap as an unwelded soup is welded back, signs and chart agree",
          "[surface][region][weld][cortex]") {
  geometry::TriangleMesh cap;
  if (!readCortex("cortex_cap.ply", cap)) return;
  geometry::TriangleMesh soup;
  for (const Eigen::Vector3i& tri : cap.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k)
      soup.vertices.push_back(cap.vertices[static_cast<std::size_t>(tri[k])]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  const Vector3d top = topVertex(cap);
  const surface::SurfaceBuildResult reference = surface::buildSurfaceModel(cap, boardParams(top));
  const surface::SurfaceBuildResult welded = surface::buildSurfaceModel(soup, boardParams(top));
  INFO(reference.error << " / " << welded.error);
  REQUIRE(reference.ok());
  REQUIRE(welded.ok());
  CHECK(welded.model->preparation.welded_vertices == soup.vertices.size() - cap.vertices.size());
  CHECK(welded.model->mesh.vertices.size() == reference.model->mesh.vertices.size());
  CHECK(welded.model->preparation.boundary_edges == reference.model->preparation.boundary_edges);
  CHECK(welded.model->preparation.non_manifold_edges == 0);
  // 10,000 points within 10 mm of the cap's top third: the same sign and distance, the same s.
  std::mt19937 rng(14);
  std::uniform_int_distribution<std::size_t> pick(0, cap.vertices.size() - 1);
  std::uniform_real_distribution<double> offset(-0.01, 0.01);
  surface::QueryScratch a, b;
  int sign_errors = 0, tested = 0;
  double worst_s = 0.0;
  while (tested < 10000) {
    const Vector3d& v = cap.vertices[pick(rng)];
    if ((v - top).norm() > 0.03) continue;
    const Vector3d p = v + Vector3d(offset(rng), offset(rng), offset(rng));
    surface::SurfacePoint pa, pb;
    surface::closestPoint(*reference.model, a, p, pa);
    surface::closestPoint(*welded.model, b, p, pb);
    sign_errors += (pa.signed_distance > 0) != (pb.signed_distance > 0);
    worst_s = std::max(worst_s, (pa.s - pb.s).norm());
    ++tested;
  }
  CHECK(sign_errors == 0);
  CHECK(worst_s < 1e-6);
}
