#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include "ipc/mesh_channel.hpp"
#include "mesh_test_support.hpp"

using ius::ipc::MeshPollStatus;
using ius::ipc::testing::gridMeshFor;
using ius::ipc::testing::isConsistentGrid;
using ius::ipc::testing::sameMesh;

namespace {

std::string uniqueName(const char* what) {
  return "/ius-test-" + std::string(what) + "-" + std::to_string(getpid());
}

constexpr ius::ipc::MeshCapacity kSmall{256, 512};

ius::ipc::MeshSlotHeader* publishedSlot(const ius::ipc::MeshWriter& writer) {
  auto* header = static_cast<ius::ipc::MeshChannelHeader*>(writer.rawRegion());
  return ius::ipc::meshSlot(writer.rawRegion(), header->published_slot.load(),
                            header->slot_bytes.load());
}

// Publishes a good mesh, then checks a bad one is rejected with `expected` in the error while
// the good mesh stays the last good one.
template <typename Corrupt>
void checkRejected(const char* what, Corrupt corrupt, const std::string& expected) {
  const std::string name = uniqueName(what);
  ius::ipc::MeshWriter writer(name, kSmall);
  ius::ipc::MeshReader reader(name);
  REQUIRE_FALSE(writer.publish(gridMeshFor(3)).has_value());
  REQUIRE(reader.poll().status == MeshPollStatus::kAccepted);
  corrupt(writer);
  const auto result = reader.poll();
  CHECK(result.status == MeshPollStatus::kRejected);
  CHECK_THAT(result.error, Catch::Contains(expected));
  REQUIRE(reader.lastGood().has_value());
  CHECK(sameMesh(*reader.lastGood(), gridMeshFor(3)));
  CHECK(reader.lastGoodVersion() == 1);
  CHECK(reader.rejectedCount() == 1);
  // The same bad mesh is reported once, not on every poll.
  CHECK(reader.poll().status == MeshPollStatus::kNoNewMesh);
  // A later good mesh is accepted again.
  REQUIRE_FALSE(writer.publish(gridMeshFor(4)).has_value());
  CHECK(reader.poll().status == MeshPollStatus::kAccepted);
  CHECK(sameMesh(*reader.lastGood(), gridMeshFor(4)));
}

}  // namespace

TEST_CASE("mesh channel: publish, accept once, keep the newest", "[ipc][mesh]") {
  const std::string name = uniqueName("mesh-basic");
  ius::ipc::MeshWriter writer(name, kSmall);
  ius::ipc::MeshReader reader(name);
  CHECK(reader.poll().status == MeshPollStatus::kNoNewMesh);
  CHECK_FALSE(reader.lastGood().has_value());
  REQUIRE_FALSE(writer.publish(gridMeshFor(1)).has_value());
  REQUIRE_FALSE(writer.publish(gridMeshFor(2)).has_value());
  const auto result = reader.poll();
  CHECK(result.status == MeshPollStatus::kAccepted);
  CHECK(result.version == 2);
  REQUIRE(reader.lastGood().has_value());
  CHECK(sameMesh(*reader.lastGood(), gridMeshFor(2)));
  CHECK(reader.poll().status == MeshPollStatus::kNoNewMesh);
  REQUIRE_FALSE(writer.publish(gridMeshFor(7)).has_value());
  CHECK(reader.poll().status == MeshPollStatus::kAccepted);
  CHECK(sameMesh(*reader.lastGood(), gridMeshFor(7)));
  CHECK(reader.lastGoodVersion() == 3);
}

TEST_CASE("mesh channel: the writer refuses a mesh over capacity", "[ipc][mesh]") {
  const std::string name = uniqueName("mesh-cap");
  ius::ipc::MeshWriter writer(name, {10, 512});
  const auto error = writer.publish(gridMeshFor(0));  // 64 vertices
  REQUIRE(error.has_value());
  CHECK_THAT(*error, Catch::Contains("vertices.size() = 64") && Catch::Contains("capacity 10"));
  CHECK(writer.lastVersion() == 0);
  CHECK_THROWS_WITH(ius::ipc::MeshWriter(uniqueName("mesh-cap2"), {300'000, 10}),
                    Catch::Contains("300000 vertices"));
}

TEST_CASE("mesh channel: a NaN vertex is rejected naming it", "[ipc][mesh]") {
  checkRejected(
      "mesh-nan",
      [](ius::ipc::MeshWriter& w) {
        auto mesh = gridMeshFor(5);
        mesh.vertices[12].y() = std::numeric_limits<double>::quiet_NaN();
        REQUIRE_FALSE(w.publish(mesh).has_value());
      },
      "vertices[12].y is nan");
}

TEST_CASE("mesh channel: an out-of-range index is rejected naming it", "[ipc][mesh]") {
  checkRejected(
      "mesh-index",
      [](ius::ipc::MeshWriter& w) {
        auto mesh = gridMeshFor(5);  // 8 + 0 = 8x8 grid: 64 vertices
        mesh.triangles[7][2] = 4100;
        REQUIRE_FALSE(w.publish(mesh).has_value());
      },
      "triangles[7][2] = 4100 is out of range [0, 64)");
}

TEST_CASE("mesh channel: counts over capacity in the slot are rejected", "[ipc][mesh]") {
  checkRejected(
      "mesh-count",
      [](ius::ipc::MeshWriter& w) {
        REQUIRE_FALSE(w.publish(gridMeshFor(5)).has_value());
        publishedSlot(w)->vertex_count.store(100000);
      },
      "vertex_count = 100000 exceeds the capacity 256");
}

TEST_CASE("mesh channel: a bad slot magic is rejected", "[ipc][mesh]") {
  checkRejected(
      "mesh-magic",
      [](ius::ipc::MeshWriter& w) {
        REQUIRE_FALSE(w.publish(gridMeshFor(5)).has_value());
        publishedSlot(w)->magic.store(0xdead);
      },
      "slot magic = 0xdead");
}

TEST_CASE("mesh channel: a bad format version is rejected", "[ipc][mesh]") {
  checkRejected(
      "mesh-format",
      [](ius::ipc::MeshWriter& w) {
        REQUIRE_FALSE(w.publish(gridMeshFor(5)).has_value());
        publishedSlot(w)->format_version.store(9);
      },
      "slot format_version = 9, expected " + std::to_string(ius::ipc::kMeshFormatVersion));
}

TEST_CASE("mesh channel: a payload changed after publishing fails the checksum", "[ipc][mesh]") {
  checkRejected(
      "mesh-crc",
      [](ius::ipc::MeshWriter& w) {
        REQUIRE_FALSE(w.publish(gridMeshFor(5)).has_value());
        ius::ipc::meshSlotVertices(publishedSlot(w))[10] += 1e-3;  // still a valid mesh
      },
      "checksum = 0x");
}

TEST_CASE("mesh channel: a region that is not a mesh channel is refused", "[ipc][mesh]") {
  const std::string name = uniqueName("mesh-header");
  auto region = ius::ipc::SharedMemoryRegion::create(name, 4096);
  CHECK_THROWS_WITH(ius::ipc::MeshReader(name), Catch::Contains("magic = 0x0, expected 0x"));
  auto* header = static_cast<ius::ipc::MeshChannelHeader*>(region.data());
  header->magic.store(ius::ipc::kMeshChannelMagic);
  header->format_version.store(ius::ipc::kMeshFormatVersion + 7);
  CHECK_THROWS_WITH(
      ius::ipc::MeshReader(name),
      Catch::Contains("format_version = " + std::to_string(ius::ipc::kMeshFormatVersion + 7) +
                      ", expected " + std::to_string(ius::ipc::kMeshFormatVersion)));
  header->format_version.store(ius::ipc::kMeshFormatVersion);
  CHECK_THROWS_WITH(ius::ipc::MeshReader(name), Catch::Contains("channel_nonce = 0"));
  header->channel_nonce.store(42);
  header->max_vertices.store(16);
  header->max_triangles.store(16);
  header->slot_bytes.store(64);
  CHECK_THROWS_WITH(ius::ipc::MeshReader(name), Catch::Contains("slot_bytes = 64"));
}

TEST_CASE("mesh channel: a reader thread never accepts a torn mesh", "[ipc][mesh]") {
  const std::string name = uniqueName("mesh-threads");
  ius::ipc::MeshWriter writer(name, kSmall);
  ius::ipc::MeshReader reader(name);
  std::atomic<bool> done{false};
  std::atomic<int> publish_errors{0};  // Catch2 assertions are not thread-safe: count instead
  std::thread writing([&] {
    for (std::uint64_t k = 1; k <= 20'000; ++k) {
      if (writer.publish(gridMeshFor(k))) publish_errors.fetch_add(1);
    }
    done.store(true);
  });
  std::uint64_t accepted = 0;
  std::uint64_t inconsistent = 0;
  std::uint64_t last_k = 0;
  std::uint64_t backwards = 0;
  while (!done.load()) {
    const auto result = reader.poll();
    if (result.status == MeshPollStatus::kAccepted) {
      ++accepted;
      std::uint64_t k = 0;
      if (!isConsistentGrid(*reader.lastGood(), &k)) ++inconsistent;
      if (k < last_k) ++backwards;
      last_k = k;
    }
  }
  writing.join();
  CHECK(publish_errors.load() == 0);
  CHECK(reader.poll().status != MeshPollStatus::kRejected);
  CHECK(accepted > 0);
  CHECK(inconsistent == 0);
  CHECK(backwards == 0);
  CHECK(reader.rejectedCount() == 0);
  CHECK(isConsistentGrid(*reader.lastGood()));
  CHECK(sameMesh(*reader.lastGood(), gridMeshFor(20'000)));
}

TEST_CASE("mesh channel: a reader in another process never accepts a torn mesh", "[ipc][mesh]") {
  const std::string name = uniqueName("mesh-process");
  constexpr std::uint64_t kMeshes = 20'000;
  ius::ipc::MeshWriter writer(name, kSmall);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // The reader process: exit code 0 only if every accepted mesh was whole and the last one
    // seen is the final mesh.
    int code = 0;
    {
      ius::ipc::MeshReader reader(name);
      std::uint64_t last_k = 0;
      for (int spins = 0; spins < 50'000'000 && last_k != kMeshes; ++spins) {
        const auto result = reader.poll();
        if (result.status == MeshPollStatus::kRejected) {
          code = 2;
          break;
        }
        if (result.status == MeshPollStatus::kAccepted) {
          std::uint64_t k = 0;
          if (!isConsistentGrid(*reader.lastGood(), &k)) {
            code = 3;
            break;
          }
          if (k < last_k) {
            code = 4;
            break;
          }
          last_k = k;
        }
      }
      if (code == 0 && last_k != kMeshes) code = 5;
    }
    _exit(code);
  }
  for (std::uint64_t k = 1; k <= kMeshes; ++k) REQUIRE_FALSE(writer.publish(gridMeshFor(k)));
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}

TEST_CASE("mesh channel: a slot caught mid-write is retried, never returned", "[ipc][mesh]") {
  const std::string name = uniqueName("mesh-midwrite");
  ius::ipc::MeshWriter writer(name, kSmall);
  ius::ipc::MeshReader reader(name);
  REQUIRE_FALSE(writer.publish(gridMeshFor(1)).has_value());
  REQUIRE(reader.poll().status == MeshPollStatus::kAccepted);
  REQUIRE_FALSE(writer.publish(gridMeshFor(2)).has_value());
  // Freeze the published slot as if its writer were half-way through (odd sequence).
  ius::ipc::MeshSlotHeader* slot = publishedSlot(writer);
  slot->sequence.fetch_add(1);
  const auto result = reader.poll(5);
  CHECK(result.status == MeshPollStatus::kBusy);
  CHECK(reader.tornRetries() == 5);
  CHECK(sameMesh(*reader.lastGood(), gridMeshFor(1)));
  slot->sequence.fetch_add(1);  // the write "completes"
  CHECK(reader.poll().status == MeshPollStatus::kAccepted);
  CHECK(sameMesh(*reader.lastGood(), gridMeshFor(2)));
}
