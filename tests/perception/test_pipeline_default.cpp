// The mesh ius-perception publishes with its defaults (1 mm voxels, 12 views, 100k triangles,
// carving and colour on) and decimations of it pass ius-control's gate: the mesh channel's
// validateMesh and the plausibility check before the swap-in (issue 14, item 10). Long: label
// integration.
#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "geometry/mesh_plausibility.hpp"
#include "perception/pipeline/sim_scan.hpp"

using namespace ius;
using namespace ius::perception;

TEST_CASE(
    "Sim scan with the published defaults: the mesh and its decimations pass the control gate") {
  const board::Board b = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  const SimScanResult r = runSimScan(b, SimScanOptions{});
  INFO(r.report());
  geometry::PlausibilityLimits limits;
  limits.up = r.plane.normal;
  limits.expected_centre = r.plane.centre;
  for (int budget : {100000, 20000, 5000, 1000}) {
    INFO("budget " << budget);
    CleaningOptions decimate;
    decimate.drop_table = false;
    decimate.triangle_budget = budget;
    const Mesh mesh = budget == 100000 ? r.mesh : cleanPhantomMesh(r.mesh, decimate);
    REQUIRE(int(mesh.triangles.size()) <= budget);
    const auto invalid = geometry::validateMesh(mesh);
    INFO((invalid ? *invalid : std::string("valid")));
    REQUIRE_FALSE(invalid);
    geometry::MeshPlausibilityFigures figures;
    const auto implausible = geometry::checkPlausibility(mesh, limits, &figures);
    INFO((implausible ? *implausible : std::string("plausible")));
    REQUIRE(figures.non_manifold_edges == 0);
    REQUIRE(figures.inconsistent_edges == 0);
    REQUIRE_FALSE(implausible);
  }
  REQUIRE(r.error.rms_m < 0.0005);
  REQUIRE(r.error.coverage > 0.95);
}
