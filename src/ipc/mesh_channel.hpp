#pragma once
// The mesh channel: perception publishes the current tissue surface (ius::geometry::TriangleMesh)
// into POSIX shared memory; ius-control's (non-RT) mesh ingest polls it. Fixed capacity,
// versioned, checksummed, double-buffered (layout and reasoning in mesh_channel_layout.hpp).
// The reader is the gate: it accepts a mesh only if it was copied untorn, its header is right
// (magic, format version, counts within capacity), its checksum matches and validateMesh()
// passes; otherwise it reports an error naming the field and value and keeps the last good mesh.
// Each bad mesh (and each bad published_slot value) is reported once, not on every poll.
// A restarted writer makes a new channel under the same name: MeshReader::checkChannel() tells,
// and the owner of the reader opens a new one (MeshIngest does).
#include <cstdint>
#include <optional>
#include <string>

#include "geometry/triangle_mesh.hpp"
#include "ipc/mesh_channel_layout.hpp"
#include "ipc/shared_memory.hpp"

namespace ius::ipc {

class MeshWriter {
 public:
  MeshWriter(const std::string& shm_name, const MeshCapacity& capacity = {});

  // Copies `mesh` into the free slot and publishes it with the next version. Returns an error
  // (nothing published) if the mesh does not fit the capacity or an index does not fit int32.
  // Content is not validated here: the reader is the gate.
  std::optional<std::string> publish(const geometry::TriangleMesh& mesh);

  std::uint64_t lastVersion() const { return version_; }
  std::uint64_t channelNonce() const { return nonce_; }
  const MeshCapacity& capacity() const { return capacity_; }
  void* rawRegion() const { return region_.data(); }  // tests corrupt slots through it

 private:
  SharedMemoryRegion region_;
  MeshCapacity capacity_;
  std::size_t slot_bytes_;
  std::uint64_t nonce_ = 0;
  std::uint64_t version_ = 0;
};

enum class MeshPollStatus {
  kNoNewMesh,  // nothing published, or the newest was already accepted or rejected
  kAccepted,   // a new mesh became the last good one
  kRejected,   // the newest mesh is bad: error says why; the last good mesh is kept
  kBusy,       // the writer overlapped every copy attempt; try again later
};

struct MeshPollResult {
  MeshPollStatus status = MeshPollStatus::kNoNewMesh;
  std::uint64_t version = 0;  // the version looked at
  std::string error;          // kRejected: "<field> = <value> ..." naming what was wrong
};

const char* toString(MeshPollStatus status);

// Is the channel a reader maps still the one its name refers to?
enum class MeshChannelState {
  kCurrent,   // yes (or it cannot be told: shm_open failed for a reason other than ENOENT)
  kReplaced,  // a new writer: another object under the name, or a new nonce in this one
  kUnlinked,  // the name is gone: the writer stopped and no new one is up yet
};
struct MeshChannelCheck {
  MeshChannelState state = MeshChannelState::kCurrent;
  std::string detail;  // what changed, e.g. "dev 24 inode 7 -> dev 24 inode 9"
};
const char* toString(MeshChannelState state);

class MeshReader {
 public:
  // Opens an existing channel; throws IpcError if its header (magic, format version, capacity
  // within the compile-time bound, region size) is wrong, naming the field and value.
  explicit MeshReader(const std::string& shm_name, const geometry::MeshLimits& limits = {});

  // Non-RT (copies and validates up to the full capacity).
  MeshPollResult poll(int attempts = 8);

  // The last accepted mesh and its version (0 = none yet).
  const std::optional<geometry::TriangleMesh>& lastGood() const { return last_good_; }
  std::uint64_t lastGoodVersion() const { return last_good_version_; }
  std::uint64_t rejectedCount() const { return rejected_; }
  std::uint64_t tornRetries() const { return torn_retries_; }
  std::uint64_t channelNonce() const { return nonce_; }
  const ShmIdentity& regionIdentity() const { return region_.identity(); }

  // Non-RT (one shm_open and fstat). Compares the nonce in the mapped header with the one read
  // at open, and the object under the name with the mapped one.
  MeshChannelCheck checkChannel() const;

 private:
  enum class CopyOutcome { kCopied, kTorn, kRejected };
  CopyOutcome copySlot(std::uint32_t slot_index, std::uint64_t& version, std::string& error);

  SharedMemoryRegion region_;
  geometry::MeshLimits limits_;
  MeshCapacity capacity_;
  std::size_t slot_bytes_ = 0;
  std::uint64_t nonce_ = 0;
  geometry::TriangleMesh scratch_;
  std::optional<geometry::TriangleMesh> last_good_;
  std::uint64_t last_good_version_ = 0;
  std::uint64_t last_seen_version_ = 0;             // accepted or rejected: not reported again
  std::optional<std::uint32_t> reported_bad_slot_;  // a bad published_slot reported once
  std::uint64_t rejected_ = 0;
  std::uint64_t torn_retries_ = 0;
};

}  // namespace ius::ipc
