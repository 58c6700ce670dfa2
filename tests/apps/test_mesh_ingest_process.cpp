// Process level (issue 10 items 9 and 10): ius-control keeps ingesting meshes when its mesh
// writer restarts (unlinks and recreates the region), as ius-sim or ius-perception do on a
// restart; and it refuses a mesh that passes validation but makes no sense, keeping its surface.
#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "geometry/brain_dome.hpp"
#include "ipc/mesh_channel.hpp"
#include "orchestrator/process.hpp"
#include "orchestrator/scratch_space.hpp"

using namespace ius;

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t countOf(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++count;
  }
  return count;
}

// Polls `path` until it holds `what` at least `times` times or the process ends (no timing is
// asserted: the deadline only bounds a hang).
bool waitForLog(orchestrator::ChildProcess& process, const std::string& path,
                const std::string& what, std::size_t times = 1) {
  for (int i = 0; i < 1500; ++i) {
    if (countOf(readFile(path), what) >= times) return true;
    if (!process.running()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

geometry::TriangleMesh domeAt(double x) {
  geometry::BrainDomeParams params;
  params.rings = 20;
  geometry::TriangleMesh mesh = geometry::makeBrainDome(params);
  for (auto& v : mesh.vertices) v.x() += x;
  return mesh;
}

struct Control {
  orchestrator::ScratchSpace scratch{"ius-mesh-ingest"};
  std::string mesh_shm = "/ius-" + scratch.token() + "-mesh";
  std::string err = scratch.path("control.err");
  orchestrator::ChildProcess process = orchestrator::ChildProcess::spawn(
      {IUS_CONTROL_BIN, "--board", IUS_BOARDS_DIR "/sim", "--no-rt", "--io", "none", "--mesh-shm",
       mesh_shm, "--state-shm", "/ius-" + scratch.token() + "-state", "--socket",
       scratch.path("control.sock"), "--log", scratch.path("rt.log"), "--stats",
       scratch.path("stats.txt")},
      scratch.path("control.out"), err);
  ~Control() { scratch.removeSharedMemory(); }
  bool waitFor(const std::string& what, std::size_t times = 1) {
    return waitForLog(process, err, what, times);
  }
  std::string stdoutText() const { return readFile(scratch.path("control.out")); }
};

}  // namespace

TEST_CASE("ius-control swaps in the mesh of a restarted mesh writer", "[apps][mesh][process]") {
  Control control;
  auto writer = std::make_unique<ipc::MeshWriter>(control.mesh_shm);
  REQUIRE_FALSE(writer->publish(domeAt(0.5)).has_value());
  REQUIRE(control.waitFor("surface swapped in", 1));

  writer.reset();  // the writer restarts: unlink, then a new region under the same name
  writer = std::make_unique<ipc::MeshWriter>(control.mesh_shm);
  REQUIRE_FALSE(writer->publish(domeAt(0.52)).has_value());
  CHECK(control.waitFor("reopened: a new writer"));
  CHECK(control.waitFor("surface swapped in", 2));

  REQUIRE(control.process.stop(10.0) == 0);
  CHECK_THAT(control.stdoutText(), Catch::Contains("meshes_swapped 2 count"));
  CHECK_THAT(control.stdoutText(), Catch::Contains("meshes_rejected 0 count"));
}

TEST_CASE("ius-control refuses an implausible mesh and keeps its surface",
          "[apps][mesh][process]") {
  Control control;
  ipc::MeshWriter writer(control.mesh_shm);
  REQUIRE_FALSE(writer.publish(domeAt(0.5)).has_value());
  REQUIRE(control.waitFor("surface swapped in", 1));
  geometry::TriangleMesh flipped = domeAt(0.5);
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  REQUIRE_FALSE(writer.publish(flipped).has_value());
  CHECK(control.waitFor("mesh version 2 refused: plausibility: flipped normals"));
  REQUIRE_FALSE(writer.publish(domeAt(0.51)).has_value());  // the next good one goes in
  CHECK(control.waitFor("surface swapped in", 2));

  REQUIRE(control.process.stop(10.0) == 0);
  const std::string err = readFile(control.err);
  CHECK(countOf(err, "plausibility: flipped normals") == 1);  // printed once
  CHECK_THAT(control.stdoutText(), Catch::Contains("meshes_swapped 2 count"));
  CHECK_THAT(control.stdoutText(), Catch::Contains("meshes_rejected 1 count"));
}
