#include <catch2/catch.hpp>

#include <unistd.h>

#include "board/board.hpp"
#include "geometry/mesh_plausibility.hpp"
#include "ipc/mesh_channel.hpp"
#include "perception/pipeline/sim_scan.hpp"

using namespace ius;
using namespace ius::perception;

namespace {

// The reduced setting: 6 views, 2 mm voxels (8 mm truncation), a 20k triangle budget.
SimScanOptions reducedOptions() {
  SimScanOptions o;
  o.views.views = 6;
  o.tsdf.voxel_m = 0.002;
  o.tsdf.truncation_m = 0.008;
  o.triangle_budget = 20000;
  return o;
}

}  // namespace

TEST_CASE("Sim scan: localise, plan, capture, fuse and clean, against ground truth") {
  const board::Board b = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  const SimScanOptions o = reducedOptions();
  const SimScanResult r = runSimScan(b, o);
  INFO(r.report());
  REQUIRE(r.centre_error_m < 0.001);
  REQUIRE(r.normal_error_deg < 0.5);
  const int reached = int(r.plan.waypoints.size()) - 1;
  REQUIRE(reached >= 4);
  REQUIRE(r.frames_fused == reached);
  REQUIRE(r.plan.views.size() == size_t(o.views.views));
  REQUIRE(r.plan.skipped.size() == size_t(o.views.views - reached));
  REQUIRE(!r.mesh.triangles.empty());
  REQUIRE(int(r.mesh.triangles.size()) <= o.triangle_budget);
  REQUIRE(!geometry::validateMesh(r.mesh));
  // Coarse voxels: looser than the 1 mm bounds, still sub-millimetre RMS.
  REQUIRE(r.error.rms_m < 0.001);
  REQUIRE(r.error.coverage > 0.90);
  // The mesh lies above the table, inside the ROI's height bound.
  for (const auto& v : r.mesh.vertices) {
    const double h = (v - r.plane.centre).dot(r.plane.normal);
    REQUIRE(h > 0.0);
    REQUIRE(h < o.roi.height_m);
  }
  const std::string report = r.report();
  REQUIRE_THAT(report, Catch::Contains("views: " + std::to_string(reached) + " reached"));
  REQUIRE_THAT(report, Catch::Contains("mesh vs ground truth: rms"));

  // What ius-perception publishes passes ius-control's gate (the channel reader).
  const std::string shm = "/ius-test-scan-" + std::to_string(::getpid());
  ipc::MeshWriter writer(shm);
  REQUIRE_FALSE(writer.publish(r.mesh));
  ipc::MeshReader reader(shm);
  const ipc::MeshPollResult poll = reader.poll();
  INFO(poll.error);
  REQUIRE(poll.status == ipc::MeshPollStatus::kAccepted);
  REQUIRE(reader.lastGood()->triangles.size() == r.mesh.triangles.size());

  // ... and the plausibility check ius-control runs before the swap-in, also after decimation.
  geometry::PlausibilityLimits limits;
  limits.up = r.plane.normal;
  limits.expected_centre = r.plane.centre;
  geometry::MeshPlausibilityFigures figures;
  const auto implausible = geometry::checkPlausibility(r.mesh, limits, &figures);
  INFO((implausible ? *implausible : std::string("plausible")));
  REQUIRE_FALSE(implausible);
  CleaningOptions decimate;
  decimate.drop_table = false;
  decimate.triangle_budget = 2000;
  const Mesh small = cleanPhantomMesh(r.mesh, decimate);
  REQUIRE(small.triangles.size() <= 2000);
  REQUIRE_FALSE(geometry::validateMesh(small));
  const auto small_implausible = geometry::checkPlausibility(small, limits, &figures);
  INFO((small_implausible ? *small_implausible : std::string("plausible")));
  REQUIRE(figures.non_manifold_edges == 0);
  REQUIRE_FALSE(small_implausible);
  // Colour was fused (the sim camera gives it) and sampled onto the published mesh.
  REQUIRE(r.mesh_rgb.size() == r.mesh.vertices.size());
}

TEST_CASE("Sim scan: a hand-eye error on the camera mount shows in the plane and the mesh") {
  const board::Board b = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  SimScanOptions o = reducedOptions();
  o.views.views = 4;
  o.mount_error = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.006));  // 6 mm along z
  const SimScanResult r = runSimScan(b, o);
  INFO(r.report());
  // Believed poses are off by the mount error: the plane moves by about the error.
  REQUIRE(r.centre_error_m > 0.003);
  REQUIRE(r.error.rms_m > 0.001);
}
