// MeshIngest (issue 10 items 9 and 10): a restarted writer's meshes are swapped in; only meshes
// that became the RT surface count as swapped; a mesh refused by the plausibility check or the
// surface build counts as rejected with its reason, and the surface in use stays.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/control/mesh_ingest.hpp"
#include "geometry/mesh_generators.hpp"
#include "ipc/mesh_channel.hpp"

using namespace ius;

namespace {

std::string uniqueName(const char* what) {
  return "/ius-test-" + std::string(what) + "-" + std::to_string(getpid());
}

geometry::TriangleMesh planeAt(double z) {
  geometry::PlaneParams params;
  params.divisions_x = params.divisions_y = 6;
  geometry::TriangleMesh mesh = geometry::makePlane(params);
  for (auto& v : mesh.vertices) v.z() = z;
  return mesh;
}

// Records what reached the RT side; refuses meshes at the z values in `refuse_z`.
struct SwapRecorder {
  std::vector<double> swapped_z;
  std::vector<double> refuse_z;
  apps::MeshIngestHooks hooks() {
    apps::MeshIngestHooks hooks;
    hooks.try_swap_in = [this](const geometry::TriangleMesh& mesh) -> std::optional<std::string> {
      const double z = mesh.vertices[0].z();
      for (double refused : refuse_z) {
        if (z == refused) return std::string("surface build: chart: refused for the test");
      }
      swapped_z.push_back(z);
      return std::nullopt;
    };
    return hooks;
  }
};

}  // namespace

TEST_CASE("mesh ingest: a restarted writer's new mesh is swapped in", "[apps][mesh][restart]") {
  const std::string name = uniqueName("ingest-restart");
  SwapRecorder recorder;
  apps::MeshIngest ingest(name, recorder.hooks(), 0.001);
  auto writer = std::make_unique<ipc::MeshWriter>(name);
  REQUIRE_FALSE(writer->publish(planeAt(0.01)).has_value());
  ingest.step();
  REQUIRE(recorder.swapped_z == std::vector<double>{0.01});

  // The writer restarts: its region is unlinked, a new one created under the same name.
  writer.reset();
  ingest.step();  // the name is gone for a while: the surface stays
  CHECK(ingest.swapped() == 1);
  writer = std::make_unique<ipc::MeshWriter>(name);
  REQUIRE_FALSE(writer->publish(planeAt(0.02)).has_value());
  ingest.step();
  CHECK(ingest.reopened() == 1);
  CHECK(recorder.swapped_z == std::vector<double>{0.01, 0.02});
  CHECK(ingest.swapped() == 2);

  // Restarted again without a gap (the new region exists before the next poll); its first
  // mesh has version 1 again, as the first writer's had.
  writer = std::make_unique<ipc::MeshWriter>(name);
  REQUIRE_FALSE(writer->publish(planeAt(0.03)).has_value());
  ingest.step();
  CHECK(ingest.reopened() == 2);
  CHECK(recorder.swapped_z == std::vector<double>{0.01, 0.02, 0.03});
  CHECK(ingest.rejected() == 0);
}

TEST_CASE("mesh ingest: a build-rejected mesh counts as rejected, not swapped", "[apps][mesh]") {
  const std::string name = uniqueName("ingest-build");
  SwapRecorder recorder;
  recorder.refuse_z = {0.02};
  apps::MeshIngest ingest(name, recorder.hooks(), 0.001);
  ipc::MeshWriter writer(name);
  REQUIRE_FALSE(writer.publish(planeAt(0.01)).has_value());
  ingest.step();
  REQUIRE_FALSE(writer.publish(planeAt(0.02)).has_value());
  ingest.step();
  CHECK(ingest.swapped() == 1);
  CHECK(ingest.rejected() == 1);
  CHECK_THAT(ingest.lastError(), Catch::Contains("mesh version 2 refused") &&
                                     Catch::Contains("surface build: chart: refused for the test"));
  CHECK_FALSE(ingest.hasPending());  // dropped, not retried every poll
  for (int i = 0; i < 5; ++i) ingest.step();
  CHECK(ingest.rejected() == 1);
  REQUIRE_FALSE(writer.publish(planeAt(0.03)).has_value());
  ingest.step();
  CHECK(ingest.swapped() == 2);
  CHECK(recorder.swapped_z == std::vector<double>{0.01, 0.03});
}

TEST_CASE("mesh ingest: an implausible mesh is refused before it can wait for a swap",
          "[apps][mesh]") {
  const std::string name = uniqueName("ingest-check");
  SwapRecorder recorder;
  apps::MeshIngestHooks hooks = recorder.hooks();
  hooks.check = [](const geometry::TriangleMesh& mesh) -> std::optional<std::string> {
    if (mesh.vertices[0].z() > 0.015) return std::string("plausibility: test: too high");
    return std::nullopt;
  };
  bool in_contact = false;
  hooks.in_contact = [&in_contact] { return in_contact; };
  hooks.distance_to = [](const geometry::TriangleMesh& mesh) -> std::optional<double> {
    return 0.05 - mesh.vertices[0].z();  // probe at z = 0.05
  };
  apps::MeshIngest ingest(name, hooks, 0.001);
  ipc::MeshWriter writer(name);
  REQUIRE_FALSE(writer.publish(planeAt(0.01)).has_value());
  ingest.step();
  REQUIRE(ingest.swapped() == 1);

  // In contact a 4 mm jump is deferred: it waits ...
  in_contact = true;
  REQUIRE_FALSE(writer.publish(planeAt(0.014)).has_value());
  ingest.step();
  CHECK(ingest.hasPending());
  // ... and a newer implausible mesh does not replace it.
  REQUIRE_FALSE(writer.publish(planeAt(0.02)).has_value());
  ingest.step();
  CHECK(ingest.rejected() == 1);
  CHECK_THAT(ingest.lastError(),
             Catch::Contains("mesh version 3 refused: plausibility: test: too high"));
  CHECK(ingest.hasPending());
  in_contact = false;
  ingest.step();
  CHECK(recorder.swapped_z == std::vector<double>{0.01, 0.014});
  CHECK(ingest.swapped() == 2);
}

TEST_CASE("mesh ingest: a mesh the channel rejects is counted once", "[apps][mesh]") {
  const std::string name = uniqueName("ingest-channel");
  SwapRecorder recorder;
  apps::MeshIngest ingest(name, recorder.hooks(), 0.001);
  ipc::MeshWriter writer(name);
  REQUIRE_FALSE(writer.publish(planeAt(0.01)).has_value());
  ingest.step();
  auto* header = static_cast<ipc::MeshChannelHeader*>(writer.rawRegion());
  header->published_slot.store(5);
  for (int i = 0; i < 10; ++i) ingest.step();
  CHECK(ingest.rejected() == 1);
  CHECK_THAT(ingest.lastError(), Catch::Contains("published_slot = 5"));
  CHECK(ingest.swapped() == 1);
}
