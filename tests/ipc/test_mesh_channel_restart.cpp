// A restarted mesh writer (it unlinks and recreates its region, or re-initialises it in place)
// must be noticed by a reader that still maps the old region (issue 10 item 9); a bad
// published_slot is reported once, not on every poll.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <memory>
#include <string>

#include "ipc/mesh_channel.hpp"
#include "mesh_test_support.hpp"

using ius::ipc::MeshChannelState;
using ius::ipc::MeshPollStatus;
using ius::ipc::testing::gridMeshFor;
using ius::ipc::testing::sameMesh;

namespace {

std::string uniqueName(const char* what) {
  return "/ius-test-" + std::string(what) + "-" + std::to_string(getpid());
}

constexpr ius::ipc::MeshCapacity kSmall{256, 512};

}  // namespace

TEST_CASE("mesh channel: a writer recreated under the same name is seen as replaced",
          "[ipc][mesh][restart]") {
  const std::string name = uniqueName("mesh-restart");
  auto first = std::make_unique<ius::ipc::MeshWriter>(name, kSmall);
  ius::ipc::MeshReader reader(name);
  REQUIRE_FALSE(first->publish(gridMeshFor(1)).has_value());
  REQUIRE(reader.poll().status == MeshPollStatus::kAccepted);
  CHECK(reader.checkChannel().state == MeshChannelState::kCurrent);
  const std::uint64_t first_nonce = first->channelNonce();
  CHECK(reader.channelNonce() == first_nonce);

  first.reset();  // the writer stops: its region is unlinked
  const auto gone = reader.checkChannel();
  CHECK(gone.state == MeshChannelState::kUnlinked);
  CHECK_THAT(gone.detail, Catch::Contains(name) && Catch::Contains("no longer exists"));

  ius::ipc::MeshWriter second(name, kSmall);  // the restarted writer
  REQUIRE_FALSE(second.publish(gridMeshFor(2)).has_value());
  CHECK(second.channelNonce() != first_nonce);
  // The old mapping keeps the dead region: polling it never shows the new mesh.
  CHECK(reader.poll().status == MeshPollStatus::kNoNewMesh);
  const auto replaced = reader.checkChannel();
  CHECK(replaced.state == MeshChannelState::kReplaced);
  CHECK_THAT(replaced.detail, Catch::Contains("is a new region") && Catch::Contains("inode"));

  ius::ipc::MeshReader reopened(name);
  CHECK(reopened.checkChannel().state == MeshChannelState::kCurrent);
  CHECK(reopened.channelNonce() == second.channelNonce());
  REQUIRE(reopened.poll().status == MeshPollStatus::kAccepted);
  CHECK(sameMesh(*reopened.lastGood(), gridMeshFor(2)));
}

TEST_CASE("mesh channel: a region re-initialised in place is seen by its nonce",
          "[ipc][mesh][restart]") {
  const std::string name = uniqueName("mesh-nonce");
  ius::ipc::MeshWriter writer(name, kSmall);
  ius::ipc::MeshReader reader(name);
  auto* header = static_cast<ius::ipc::MeshChannelHeader*>(writer.rawRegion());
  header->channel_nonce.store(writer.channelNonce() ^ 0x5a5a);  // as a writer starting over would
  const auto check = reader.checkChannel();
  CHECK(check.state == MeshChannelState::kReplaced);
  CHECK_THAT(check.detail, Catch::Contains("channel_nonce") && Catch::Contains("in place"));
}

TEST_CASE("shared memory: an old creator going away leaves a newer region under the name",
          "[ipc][shm][restart]") {
  const std::string name = uniqueName("shm-owner");
  auto old_region = ius::ipc::SharedMemoryRegion::create(name, 4096);
  const auto new_region = ius::ipc::SharedMemoryRegion::create(name, 4096);  // replaces it
  CHECK_FALSE(old_region.identity() == new_region.identity());
  REQUIRE(ius::ipc::shmIdentity(name) == std::optional(new_region.identity()));
  old_region = {};  // the old owner exits after the new one started
  CHECK(ius::ipc::shmIdentity(name) == std::optional(new_region.identity()));
  CHECK(ius::ipc::SharedMemoryRegion::open(name).identity() == new_region.identity());
}

TEST_CASE("shared memory: the creator unlinks its own region", "[ipc][shm]") {
  const std::string name = uniqueName("shm-unlink");
  { const auto region = ius::ipc::SharedMemoryRegion::create(name, 4096); }
  CHECK_FALSE(ius::ipc::shmIdentity(name).has_value());
}

TEST_CASE("mesh channel: a bad published_slot is reported once per value, not every poll",
          "[ipc][mesh]") {
  const std::string name = uniqueName("mesh-slot");
  ius::ipc::MeshWriter writer(name, kSmall);
  ius::ipc::MeshReader reader(name);
  REQUIRE_FALSE(writer.publish(gridMeshFor(1)).has_value());
  REQUIRE(reader.poll().status == MeshPollStatus::kAccepted);
  auto* header = static_cast<ius::ipc::MeshChannelHeader*>(writer.rawRegion());
  const std::uint32_t good_slot = header->published_slot.load();
  header->published_slot.store(7);
  const auto first = reader.poll();
  CHECK(first.status == MeshPollStatus::kRejected);
  CHECK_THAT(first.error, Catch::Contains("published_slot = 7"));
  for (int i = 0; i < 50; ++i) CHECK(reader.poll().status == MeshPollStatus::kNoNewMesh);
  CHECK(reader.rejectedCount() == 1);
  header->published_slot.store(9);  // a different bad value is news
  CHECK(reader.poll().status == MeshPollStatus::kRejected);
  CHECK(reader.rejectedCount() == 2);
  header->published_slot.store(good_slot);
  CHECK(reader.poll().status == MeshPollStatus::kNoNewMesh);
  REQUIRE_FALSE(writer.publish(gridMeshFor(2)).has_value());
  CHECK(reader.poll().status == MeshPollStatus::kAccepted);
  CHECK(sameMesh(*reader.lastGood(), gridMeshFor(2)));
  CHECK(reader.rejectedCount() == 2);
}
