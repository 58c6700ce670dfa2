// SurfaceSwap (issue 10 item 10): plausibility against the board, then the surface build, then
// the SurfaceSlot; a refused mesh leaves the previous surface in place. Wired into MeshIngest.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <memory>
#include <string>

#include "apps/control/mesh_ingest.hpp"
#include "apps/control/surface_swap.hpp"
#include "board/board.hpp"
#include "control/surface/surface_slot.hpp"
#include "geometry/brain_dome.hpp"
#include "geometry/mesh_generators.hpp"
#include "geometry/ply_io.hpp"
#include "ipc/mesh_channel.hpp"
#ifdef IUS_HAVE_BUS_SIM
#include "sim/bus_sim/phantom_scene.hpp"
#endif

using namespace ius;
using Catch::Contains;

namespace {

std::string uniqueName(const char* what) {
  return "/ius-test-" + std::string(what) + "-" + std::to_string(getpid());
}

const board::Board& simBoard() {
  static const board::Board board = board::loadBoard(IUS_BOARDS_DIR "/sim");
  return board;
}

// The phantom ius-sim publishes: the brain dome on the table at (0.5, 0, 0).
geometry::TriangleMesh simDome() {
#ifdef IUS_HAVE_BUS_SIM
  return sim::makeDomeScene(sim::defaultBaseTPhantom()).mesh;  // as ius-sim: 40 rings
#else
  geometry::BrainDomeParams params;
  params.rings = 24;
  geometry::TriangleMesh mesh = geometry::makeBrainDome(params);
  for (auto& v : mesh.vertices) v.x() += 0.5;
  return mesh;
#endif
}

geometry::TriangleMesh flipped(geometry::TriangleMesh mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

geometry::TriangleMesh scaled(geometry::TriangleMesh mesh, double factor) {
  for (auto& v : mesh.vertices) v *= factor;
  return mesh;
}

geometry::TriangleMesh moved(geometry::TriangleMesh mesh, const Eigen::Vector3d& offset) {
  for (auto& v : mesh.vertices) v += offset;
  return mesh;
}

}  // namespace

TEST_CASE("surface swap: the board's limits", "[apps][surface_swap]") {
  const geometry::PlausibilityLimits limits = apps::plausibilityLimitsFromBoard(simBoard());
  CHECK(limits.up.isApprox(Eigen::Vector3d::UnitZ()));
  REQUIRE(limits.workspace.has_value());
  CHECK(limits.workspace->min().isApprox(simBoard().limits.workspace_min));
  CHECK(limits.min_extent_m == simBoard().scan.chart_focus_radius_m);
  CHECK_FALSE(limits.expected_centre.has_value());
}

TEST_CASE("surface swap: the ius-sim dome passes and becomes the surface", "[apps][surface_swap]") {
  surface::SurfaceSlot slot;
  apps::SurfaceSwap swap(simBoard(), slot);
  const geometry::TriangleMesh dome = simDome();
  CHECK(swap.checkPlausible(dome) == std::nullopt);
  CHECK(swap.swapIn(dome) == std::nullopt);
  REQUIRE(slot.current() != nullptr);
  CHECK(slot.current()->mesh.triangles.size() == dome.triangles.size());
}

TEST_CASE("surface swap: a refused build leaves the slot unchanged", "[apps][surface_swap]") {
  board::Board board = simBoard();
  board.scan.chart_s1_direction = Eigen::Vector3d::UnitZ();  // along the plane's normal
  surface::SurfaceSlot slot;
  apps::SurfaceSwap swap(board, slot);
  geometry::PlaneParams params;
  params.divisions_x = params.divisions_y = 8;
  const geometry::TriangleMesh plane =
      moved(geometry::makePlane(params), Eigen::Vector3d(0.5, 0.0, 0.05));
  REQUIRE(swap.checkPlausible(plane) == std::nullopt);
  const auto refused = swap.swapIn(plane);
  REQUIRE(refused.has_value());
  CHECK_THAT(*refused, Contains("surface build: chart: chart s1_direction is normal"));
  CHECK(slot.current() == nullptr);
}

TEST_CASE("surface swap: the localised plane sets up and the expected centre",
          "[apps][surface_swap]") {
  surface::SurfaceSlot slot;
  apps::SurfaceSwap swap(simBoard(), slot);
  // A flat phantom on a plane tilted 70 deg about x: a wall against the board's +z ...
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(70.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).matrix();
  geometry::PlaneParams params;
  params.divisions_x = params.divisions_y = 8;
  geometry::TriangleMesh tilted = geometry::makePlane(params);
  const Eigen::Vector3d pivot(0.5, 0.0, 0.3);
  for (auto& v : tilted.vertices) v = pivot + tilt * v;
  const auto wall = swap.checkPlausible(tilted);
  REQUIRE(wall.has_value());
  CHECK_THAT(*wall, Contains("vertical wall"));
  // ... but the right surface once the plane is localised with that normal,
  swap.setLocalisedPlane(pivot, tilt * Eigen::Vector3d::UnitZ());
  CHECK(swap.checkPlausible(tilted) == std::nullopt);
  CHECK(swap.swapIn(tilted) == std::nullopt);
  // and a mesh far from the localised plane's centre is refused.
  swap.setLocalisedPlane(pivot + Eigen::Vector3d(0.0, 0.5, 0.0), tilt * Eigen::Vector3d::UnitZ());
  const auto far = swap.checkPlausible(tilted);
  REQUIRE(far.has_value());
  CHECK_THAT(*far, Contains("far from the plane centre"));
}

TEST_CASE("mesh ingest with surface swap: implausible meshes leave the surface in place",
          "[apps][mesh][surface_swap]") {
  const std::string name = uniqueName("ingest-plausible");
  surface::SurfaceSlot slot;
  apps::SurfaceSwap swap(simBoard(), slot);
  apps::MeshIngestHooks hooks;
  swap.attachTo(hooks);
  apps::MeshIngest ingest(name, hooks, 0.001);
  ipc::MeshWriter writer(name);
  const geometry::TriangleMesh dome = simDome();
  REQUIRE_FALSE(writer.publish(dome).has_value());
  ingest.step();
  REQUIRE(ingest.swapped() == 1);
  REQUIRE(slot.current() != nullptr);
  const std::uint64_t model_id = slot.current()->id;

  const struct {
    geometry::TriangleMesh mesh;
    const char* reason;
  } bad[] = {
      {flipped(dome), "plausibility: flipped normals: mean face normal . up = -0."},
      {scaled(moved(dome, {-0.5, 0.0, -0.03}), 1000.0), "plausibility: huge: extent 160 m"},
      {scaled(dome, 1e-3), "plausibility: tiny: extent 0.00016 m"},
      {moved(dome, {3.0, 0.0, 0.0}), "plausibility: outside the workspace"},
  };
  std::uint64_t rejected = 0;
  for (const auto& c : bad) {
    INFO(c.reason);
    REQUIRE_FALSE(writer.publish(c.mesh).has_value());
    ingest.step();
    ingest.step();  // reported once, not again on the next poll
    CHECK(ingest.rejected() == ++rejected);
    CHECK_THAT(ingest.lastError(), Contains(c.reason));
    CHECK(ingest.swapped() == 1);
    CHECK(slot.current()->id == model_id);
  }
  REQUIRE_FALSE(writer.publish(moved(dome, {0.0, 0.05, 0.0})).has_value());
  ingest.step();
  CHECK(ingest.swapped() == 2);
  CHECK(slot.current()->id != model_id);
}

#ifdef IUS_CORTEX_DATA_DIR
TEST_CASE("surface swap: the real cortex cap in the work cell becomes the surface",
          "[apps][surface_swap][cortex]") {
  geometry::TriangleMesh cap;
  REQUIRE(geometry::readPly(IUS_CORTEX_DATA_DIR "/cortex_cap.ply", cap) == std::nullopt);
  // On the table where the dome stands: centred at x = 0.5, its lowest point on z = 0.
  Eigen::AlignedBox3d box;
  for (const auto& v : cap.vertices) box.extend(v);
  cap = moved(cap, Eigen::Vector3d(0.5, 0.0, 0.0) -
                       Eigen::Vector3d(box.center().x(), box.center().y(), box.min().z()));
  surface::SurfaceSlot slot;
  apps::SurfaceSwap swap(simBoard(), slot);
  CHECK(swap.checkPlausible(cap) == std::nullopt);
  CHECK(swap.swapIn(cap) == std::nullopt);
  CHECK(slot.current() != nullptr);
}
#endif
