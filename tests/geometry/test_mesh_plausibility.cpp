// Plausibility checks (issue 10 item 10): each implausible case that validateMesh() lets
// through is refused naming the check and the value; the phantom dome, analytic test surfaces,
// noisy or holed scans and the real exposed cortex pass.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <tuple>

#include "geometry/brain_dome.hpp"
#include "geometry/mesh_generators.hpp"
#include "geometry/mesh_perturbation.hpp"
#include "geometry/mesh_plausibility.hpp"
#include "geometry/ply_io.hpp"

using namespace ius::geometry;
using Catch::Contains;

namespace {

// The sim work cell: the dome stands on the table at (0.5, 0, 0); limits as the sim board's.
PlausibilityLimits simLimits() {
  PlausibilityLimits limits;
  limits.workspace =
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.2, -0.8, 0.0), Eigen::Vector3d(1.0, 0.8, 1.3));
  return limits;
}

TriangleMesh moved(TriangleMesh mesh, const Eigen::Vector3d& offset) {
  for (auto& v : mesh.vertices) v += offset;
  return mesh;
}

TriangleMesh scaled(TriangleMesh mesh, double factor) {
  for (auto& v : mesh.vertices) v *= factor;
  return mesh;
}

TriangleMesh rotated(TriangleMesh mesh, const Eigen::Matrix3d& rotation) {
  for (auto& v : mesh.vertices) v = rotation * v;
  return mesh;
}

TriangleMesh flipped(TriangleMesh mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

TriangleMesh merged(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh out = a;
  const int offset = static_cast<int>(a.vertices.size());
  out.vertices.insert(out.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) out.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  return out;
}

// Merges vertices that coincide on a 1e-9 m grid.
TriangleMesh welded(const TriangleMesh& mesh) {
  TriangleMesh out;
  std::map<std::tuple<long long, long long, long long>, int> index;
  std::vector<int> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    const auto key = std::make_tuple(std::llround(v.x() * 1e9), std::llround(v.y() * 1e9),
                                     std::llround(v.z() * 1e9));
    const auto [it, inserted] = index.emplace(key, static_cast<int>(out.vertices.size()));
    if (inserted) out.vertices.push_back(v);
    remap[i] = it->second;
  }
  for (const auto& t : mesh.triangles)
    out.triangles.emplace_back(remap[t[0]], remap[t[1]], remap[t[2]]);
  return out;
}

// Every triangle with its own three vertices: what an unwelded exporter writes.
TriangleMesh soup(const TriangleMesh& mesh) {
  TriangleMesh out;
  for (const auto& t : mesh.triangles) {
    const int base = static_cast<int>(out.vertices.size());
    for (int k = 0; k < 3; ++k) out.vertices.push_back(mesh.vertices[t[k]]);
    out.triangles.emplace_back(base, base + 1, base + 2);
  }
  return out;
}

TriangleMesh simDome(int rings = 24) {
  BrainDomeParams params;
  params.rings = rings;
  return moved(makeBrainDome(params), Eigen::Vector3d(0.5, 0.0, 0.0));
}

TriangleMesh plane(double size = 0.2, int divisions = 10) {
  PlaneParams params;
  params.size_x = params.size_y = size;
  params.divisions_x = params.divisions_y = divisions;
  return makePlane(params);
}

// Refused with every fragment in `expected`, after passing validation.
void checkRefused(const TriangleMesh& mesh, const PlausibilityLimits& limits,
                  std::initializer_list<const char*> expected) {
  REQUIRE(validateMesh(mesh) == std::nullopt);
  const auto refused = checkPlausibility(mesh, limits);
  REQUIRE(refused.has_value());
  for (const char* fragment : expected) CHECK_THAT(*refused, Contains(fragment));
}

}  // namespace

TEST_CASE("plausibility: the phantom and analytic surfaces pass", "[geometry][plausibility]") {
  MeshPlausibilityFigures figures;
  CHECK(checkPlausibility(simDome(40), simLimits(), &figures) == std::nullopt);
  CHECK(figures.boundary_edges > 0);
  CHECK(figures.components == 1);
  CHECK(figures.up_alignment > 0.5);
  CHECK(checkPlausibility(moved(plane(), {0.5, 0.0, 0.05}), simLimits()) == std::nullopt);
  SphereCapParams cap;
  cap.rings = 16;
  CHECK(checkPlausibility(makeSphereCap(cap)) == std::nullopt);
}

TEST_CASE("plausibility: noisy and holed scans of the dome pass", "[geometry][plausibility]") {
  const TriangleMesh dome = simDome();
  CHECK(checkPlausibility(addNoise(dome, 2e-4, 3), simLimits()) == std::nullopt);
  HoleParams holes;
  holes.count = 4;
  holes.radius = 0.008;
  CHECK(checkPlausibility(punchHoles(dome, holes), simLimits()) == std::nullopt);
}

TEST_CASE("plausibility: flipped normals", "[geometry][plausibility]") {
  checkRefused(flipped(simDome()), simLimits(),
               {"plausibility: flipped normals: mean face normal . up = -0.", "need >= 0.2"});
}

TEST_CASE("plausibility: a vertical wall, and the same wall against its own plane normal",
          "[geometry][plausibility]") {
  const Eigen::Matrix3d upright = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).matrix();
  const TriangleMesh wall = moved(rotated(plane(), upright), {0.5, 0.0, 0.2});
  checkRefused(wall, simLimits(), {"plausibility: vertical wall: 100% of the area", "60 deg"});
  PlausibilityLimits localised = simLimits();
  localised.up = upright * Eigen::Vector3d::UnitZ();
  CHECK(checkPlausibility(wall, localised) == std::nullopt);
}

TEST_CASE("plausibility: a 0.1 mm patch", "[geometry][plausibility]") {
  checkRefused(moved(plane(1e-4, 4), {0.5, 0.0, 0.05}), simLimits(),
               {"plausibility: tiny: extent 0.0001 m < min_extent_m 0.04"});
  // Long but thin: the extent passes, the area does not.
  PlaneParams strip;
  strip.size_x = 0.1;
  strip.size_y = 0.005;
  checkRefused(moved(makePlane(strip), {0.5, 0.0, 0.05}), simLimits(),
               {"plausibility: tiny: area 0.0005 m^2 < min_area_m2"});
}

TEST_CASE("plausibility: a brain 1000 times too large, centred on the origin",
          "[geometry][plausibility]") {
  BrainDomeParams params;
  params.rings = 24;
  // The dome in mm read as m, centred on the origin: within validation's 100 m coordinates.
  const TriangleMesh huge = moved(scaled(makeBrainDome(params), 1000.0), {0.0, 0.0, -30.0});
  checkRefused(huge, simLimits(), {"plausibility: huge: extent 160 m > max_extent_m 0.5", "units"});
}

TEST_CASE("plausibility: centred far from the workspace or the plane centre",
          "[geometry][plausibility]") {
  checkRefused(moved(simDome(), {2.0, 0.0, 0.0}), simLimits(),
               {"plausibility: outside the workspace: centre (2.5, ", "is not in (-0.2, -0.8, 0)"});
  PlausibilityLimits localised = simLimits();
  localised.expected_centre = Eigen::Vector3d(0.5, 0.4, 0.0);
  checkRefused(simDome(), localised,
               {"plausibility: far from the plane centre:", "(max_centre_offset_m 0.25)"});
  localised.expected_centre = Eigen::Vector3d(0.5, 0.02, 0.0);
  CHECK(checkPlausibility(simDome(), localised) == std::nullopt);
}

TEST_CASE("plausibility: disconnected pieces, but a speck is tolerated",
          "[geometry][plausibility]") {
  const TriangleMesh dome = simDome();
  const TriangleMesh two = merged(dome, moved(plane(0.1, 6), {0.5, 0.3, 0.01}));
  checkRefused(two, simLimits(), {"plausibility: disconnected: 2 pieces", "2 components in all"});
  const TriangleMesh speck = merged(dome, moved(plane(0.005, 2), {0.5, 0.3, 0.01}));
  MeshPlausibilityFigures figures;
  CHECK(checkPlausibility(speck, simLimits(), &figures) == std::nullopt);
  CHECK(figures.components == 2);
  CHECK(figures.significant_components == 1);
}

TEST_CASE("plausibility: a closed surface", "[geometry][plausibility]") {
  SphereCapParams half;
  half.cap_angle = M_PI / 2;
  half.rings = 12;
  const TriangleMesh top = makeSphereCap(half);
  TriangleMesh bottom = flipped(top);
  for (auto& v : bottom.vertices) v.z() = -v.z();
  const TriangleMesh ball = moved(welded(merged(top, bottom)), {0.5, 0.0, 0.2});
  checkRefused(ball, simLimits(), {"plausibility: closed: 0 boundary edges of", "watertight"});
  PlausibilityLimits allow = simLimits();
  allow.refuse_closed = false;  // then the orientation says what is wrong: a ball faces all ways
  checkRefused(
      ball, allow,
      {"plausibility: no facing side (a closed or folded surface", "mean face normal . up = "});
}

TEST_CASE("plausibility: unwelded triangle soup", "[geometry][plausibility]") {
  const TriangleMesh unwelded = soup(moved(plane(0.2, 10), {0.5, 0.0, 0.05}));
  checkRefused(unwelded, simLimits(), {"plausibility: soup: 0 of 600 edges shared", "unwelded"});
}

TEST_CASE("plausibility: a non-manifold edge", "[geometry][plausibility]") {
  TriangleMesh fin = moved(plane(0.2, 10), {0.5, 0.0, 0.05});
  // A third triangle on an interior edge of the plane, standing up from it.
  const Eigen::Vector3i& t = fin.triangles[50];
  const Eigen::Vector3d top =
      0.5 * (fin.vertices[t[0]] + fin.vertices[t[1]]) + Eigen::Vector3d(0, 0, 0.01);
  fin.vertices.push_back(top);
  fin.triangles.emplace_back(t[0], t[1], static_cast<int>(fin.vertices.size()) - 1);
  checkRefused(fin, simLimits(), {"plausibility: non-manifold: 1 of", "three or more triangles"});
}

TEST_CASE("plausibility: inconsistent winding", "[geometry][plausibility]") {
  TriangleMesh mixed = moved(plane(0.2, 10), {0.5, 0.0, 0.05});
  for (auto& t : mixed.triangles) {
    if (mixed.vertices[t[0]].x() < 0.45) std::swap(t[1], t[2]);  // a strip turned over
  }
  checkRefused(mixed, simLimits(), {"plausibility: inconsistent winding:", "run the same way"});
}

TEST_CASE("plausibility: an up that is no direction is named", "[geometry][plausibility]") {
  PlausibilityLimits limits;
  limits.up = Eigen::Vector3d::Zero();
  const auto refused = checkPlausibility(plane(), limits);
  REQUIRE(refused.has_value());
  CHECK_THAT(*refused, Contains("up = (0, 0, 0) is not a direction"));
}

#ifdef IUS_CORTEX_DATA_DIR
// The real ICBM152 left hemisphere (MNI, metres) and its exposed dorsal cap: the cap passes in
// the work cell; the closed hemisphere is refused as closed (the chart cannot flatten it and
// most of it, the medial face and the underside, is not reachable by the probe).
TEST_CASE("plausibility: the real cortex cap passes, the closed hemisphere is refused",
          "[geometry][plausibility][cortex]") {
  TriangleMesh cap, hemisphere;
  REQUIRE(readPly(IUS_CORTEX_DATA_DIR "/cortex_cap.ply", cap) == std::nullopt);
  REQUIRE(readPly(IUS_CORTEX_DATA_DIR "/cortex_hemisphere.ply", hemisphere) == std::nullopt);
  const auto onTable = [](const TriangleMesh& mesh) {
    Eigen::AlignedBox3d box;
    for (const auto& v : mesh.vertices) box.extend(v);
    return moved(mesh, Eigen::Vector3d(0.5, 0.0, 0.0) -
                           Eigen::Vector3d(box.center().x(), box.center().y(), box.min().z()));
  };
  MeshPlausibilityFigures figures;
  CHECK(checkPlausibility(onTable(cap), simLimits(), &figures) == std::nullopt);
  CHECK(figures.boundary_edges == 1778);  // as the data's README counts them
  CHECK(figures.non_manifold_edges == 0);
  CHECK(figures.components == 1);
  // In its own MNI coordinates (no workspace known) it passes too.
  CHECK(checkPlausibility(cap) == std::nullopt);

  checkRefused(onTable(hemisphere), simLimits(),
               {"plausibility: closed: 0 boundary edges of 122880", "watertight"});
  // The cap flipped, and in mm centred on the origin (the '1000x' case on real data).
  checkRefused(flipped(onTable(cap)), simLimits(), {"plausibility: flipped normals"});
  Eigen::AlignedBox3d box;
  for (const auto& v : cap.vertices) box.extend(v);
  checkRefused(scaled(moved(cap, -box.center()), 1000.0), simLimits(),
               {"plausibility: huge: extent 93.18 m", "units"});
}
#endif
