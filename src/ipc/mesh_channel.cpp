#include "ipc/mesh_channel.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>
#include <random>

#include "ipc/crc32.hpp"

namespace ius::ipc {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "vertices are copied as doubles");
static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(std::int32_t), "indices are copied as int32");

namespace {

std::string hex(std::uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof(text), "0x%llx", static_cast<unsigned long long>(value));
  return text;
}

// Distinct for every channel creation: random bits mixed with the time and the pid (in case
// random_device is deterministic on some platform), never 0.
std::uint64_t newChannelNonce() {
  std::random_device device;
  std::uint64_t nonce = (std::uint64_t{device()} << 32) ^ device();
  nonce ^= static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  nonce ^= static_cast<std::uint64_t>(getpid()) << 20;
  std::seed_seq seed{static_cast<std::uint32_t>(nonce), static_cast<std::uint32_t>(nonce >> 32)};
  std::mt19937_64 mix(seed);
  nonce = mix();
  return nonce == 0 ? 1 : nonce;
}

}  // namespace

std::uint32_t meshChecksum(std::uint64_t mesh_version, std::uint32_t vertex_count,
                           std::uint32_t triangle_count, const double* vertices,
                           const std::int32_t* triangles) noexcept {
  unsigned char head[16];
  std::memcpy(head, &mesh_version, 8);
  std::memcpy(head + 8, &vertex_count, 4);
  std::memcpy(head + 12, &triangle_count, 4);
  std::uint32_t crc = crc32(head, sizeof(head));
  crc = crc32(vertices, std::size_t{vertex_count} * 3 * sizeof(double), crc);
  return crc32(triangles, std::size_t{triangle_count} * 3 * sizeof(std::int32_t), crc);
}

const char* toString(MeshPollStatus status) {
  switch (status) {
    case MeshPollStatus::kNoNewMesh:
      return "no_new_mesh";
    case MeshPollStatus::kAccepted:
      return "accepted";
    case MeshPollStatus::kRejected:
      return "rejected";
    case MeshPollStatus::kBusy:
      return "busy";
  }
  return "unknown";
}

const char* toString(MeshChannelState state) {
  switch (state) {
    case MeshChannelState::kCurrent:
      return "current";
    case MeshChannelState::kReplaced:
      return "replaced";
    case MeshChannelState::kUnlinked:
      return "unlinked";
  }
  return "unknown";
}

MeshWriter::MeshWriter(const std::string& shm_name, const MeshCapacity& capacity)
    : capacity_(capacity), slot_bytes_(meshSlotBytes(capacity)) {
  if (capacity.max_vertices == 0 || capacity.max_vertices > kMeshMaxVerticesBound ||
      capacity.max_triangles == 0 || capacity.max_triangles > kMeshMaxTrianglesBound) {
    throw IpcError("mesh channel '" + shm_name + "': capacity " +
                   std::to_string(capacity.max_vertices) + " vertices / " +
                   std::to_string(capacity.max_triangles) + " triangles is outside (0, " +
                   std::to_string(kMeshMaxVerticesBound) + "] / (0, " +
                   std::to_string(kMeshMaxTrianglesBound) + "]");
  }
  region_ = SharedMemoryRegion::create(shm_name, meshChannelBytes(capacity));
  auto* header = new (region_.data()) MeshChannelHeader{};
  header->format_version.store(kMeshFormatVersion, std::memory_order_relaxed);
  header->max_vertices.store(capacity.max_vertices, std::memory_order_relaxed);
  header->max_triangles.store(capacity.max_triangles, std::memory_order_relaxed);
  header->slot_bytes.store(slot_bytes_, std::memory_order_relaxed);
  header->published_slot.store(1, std::memory_order_relaxed);  // the first publish fills slot 0
  header->publish_count.store(0, std::memory_order_relaxed);
  nonce_ = newChannelNonce();
  header->channel_nonce.store(nonce_, std::memory_order_relaxed);
  for (std::uint32_t slot = 0; slot < 2; ++slot) {
    new (meshSlot(region_.data(), slot, slot_bytes_)) MeshSlotHeader{};
  }
  header->magic.store(kMeshChannelMagic, std::memory_order_release);
}

std::optional<std::string> MeshWriter::publish(const geometry::TriangleMesh& mesh) {
  if (mesh.vertices.size() > capacity_.max_vertices) {
    return "vertices.size() = " + std::to_string(mesh.vertices.size()) +
           " exceeds the channel capacity " + std::to_string(capacity_.max_vertices);
  }
  if (mesh.triangles.size() > capacity_.max_triangles) {
    return "triangles.size() = " + std::to_string(mesh.triangles.size()) +
           " exceeds the channel capacity " + std::to_string(capacity_.max_triangles);
  }
  auto* header = static_cast<MeshChannelHeader*>(region_.data());
  const std::uint32_t slot_index = 1u - header->published_slot.load(std::memory_order_relaxed);
  MeshSlotHeader* slot = meshSlot(region_.data(), slot_index, slot_bytes_);
  const auto vertex_count = static_cast<std::uint32_t>(mesh.vertices.size());
  const auto triangle_count = static_cast<std::uint32_t>(mesh.triangles.size());
  const std::uint64_t version = version_ + 1;

  const std::uint64_t sequence = slot->sequence.load(std::memory_order_relaxed);
  slot->sequence.store(sequence + 1, std::memory_order_relaxed);  // odd: being written
  std::atomic_thread_fence(std::memory_order_release);
  double* vertices = meshSlotVertices(slot);
  std::int32_t* triangles = meshSlotTriangles(slot, capacity_.max_vertices);
  if (vertex_count > 0) {
    std::memcpy(vertices, mesh.vertices.data(), std::size_t{vertex_count} * 3 * sizeof(double));
  }
  if (triangle_count > 0) {
    std::memcpy(triangles, mesh.triangles.data(),
                std::size_t{triangle_count} * 3 * sizeof(std::int32_t));
  }
  slot->magic.store(kMeshSlotMagic, std::memory_order_relaxed);
  slot->format_version.store(kMeshFormatVersion, std::memory_order_relaxed);
  slot->mesh_version.store(version, std::memory_order_relaxed);
  slot->vertex_count.store(vertex_count, std::memory_order_relaxed);
  slot->triangle_count.store(triangle_count, std::memory_order_relaxed);
  slot->checksum.store(meshChecksum(version, vertex_count, triangle_count, vertices, triangles),
                       std::memory_order_relaxed);
  slot->sequence.store(sequence + 2, std::memory_order_release);

  header->published_slot.store(slot_index, std::memory_order_release);
  header->publish_count.fetch_add(1, std::memory_order_release);
  version_ = version;
  return std::nullopt;
}

MeshReader::MeshReader(const std::string& shm_name, const geometry::MeshLimits& limits)
    : region_(SharedMemoryRegion::open(shm_name)), limits_(limits) {
  const std::string where = "mesh channel '" + shm_name + "': ";
  if (region_.size() < sizeof(MeshChannelHeader)) {
    throw IpcError(where + "region size " + std::to_string(region_.size()) +
                   " is smaller than its header");
  }
  const auto* header = static_cast<const MeshChannelHeader*>(region_.data());
  const std::uint64_t magic = header->magic.load(std::memory_order_acquire);
  if (magic != kMeshChannelMagic) {
    throw IpcError(where + "magic = " + hex(magic) + ", expected " + hex(kMeshChannelMagic));
  }
  const std::uint32_t version = header->format_version.load(std::memory_order_relaxed);
  if (version != kMeshFormatVersion) {
    throw IpcError(where + "format_version = " + std::to_string(version) + ", expected " +
                   std::to_string(kMeshFormatVersion));
  }
  capacity_.max_vertices = header->max_vertices.load(std::memory_order_relaxed);
  capacity_.max_triangles = header->max_triangles.load(std::memory_order_relaxed);
  if (capacity_.max_vertices > kMeshMaxVerticesBound) {
    throw IpcError(where + "max_vertices = " + std::to_string(capacity_.max_vertices) +
                   " exceeds the bound " + std::to_string(kMeshMaxVerticesBound));
  }
  if (capacity_.max_triangles > kMeshMaxTrianglesBound) {
    throw IpcError(where + "max_triangles = " + std::to_string(capacity_.max_triangles) +
                   " exceeds the bound " + std::to_string(kMeshMaxTrianglesBound));
  }
  nonce_ = header->channel_nonce.load(std::memory_order_relaxed);
  if (nonce_ == 0) throw IpcError(where + "channel_nonce = 0: the writer did not set it");
  slot_bytes_ = header->slot_bytes.load(std::memory_order_relaxed);
  if (slot_bytes_ != meshSlotBytes(capacity_) || region_.size() < meshChannelBytes(capacity_)) {
    throw IpcError(where + "slot_bytes = " + std::to_string(slot_bytes_) + " / region size " +
                   std::to_string(region_.size()) + " do not match the capacity (expected " +
                   std::to_string(meshSlotBytes(capacity_)) + " / " +
                   std::to_string(meshChannelBytes(capacity_)) + ")");
  }
}

MeshChannelCheck MeshReader::checkChannel() const {
  MeshChannelCheck check;
  const auto* header = static_cast<const MeshChannelHeader*>(region_.data());
  const std::uint64_t nonce = header->channel_nonce.load(std::memory_order_acquire);
  if (nonce != nonce_) {
    check.state = MeshChannelState::kReplaced;
    check.detail = "channel_nonce " + hex(nonce_) + " -> " + hex(nonce) +
                   " (the region was re-initialised in place)";
    return check;
  }
  std::optional<ShmIdentity> named;
  try {
    named = shmIdentity(region_.name());
  } catch (const IpcError& error) {
    check.detail = error.what();  // cannot tell: keep the channel we have
    return check;
  }
  if (!named) {
    check.state = MeshChannelState::kUnlinked;
    check.detail = "'" + region_.name() + "' no longer exists (its writer stopped)";
  } else if (!(*named == region_.identity())) {
    check.state = MeshChannelState::kReplaced;
    check.detail = "'" + region_.name() + "' is a new region (" + region_.identity().describe() +
                   " -> " + named->describe() + ")";
  }
  return check;
}

MeshReader::CopyOutcome MeshReader::copySlot(std::uint32_t slot_index, std::uint64_t& version,
                                             std::string& error) {
  MeshSlotHeader* slot = meshSlot(region_.data(), slot_index, slot_bytes_);
  const std::uint64_t before = slot->sequence.load(std::memory_order_acquire);
  if (before & 1u) return CopyOutcome::kTorn;
  version = slot->mesh_version.load(std::memory_order_relaxed);
  const std::uint64_t magic = slot->magic.load(std::memory_order_relaxed);
  const std::uint32_t format = slot->format_version.load(std::memory_order_relaxed);
  const std::uint32_t vertex_count = slot->vertex_count.load(std::memory_order_relaxed);
  const std::uint32_t triangle_count = slot->triangle_count.load(std::memory_order_relaxed);
  const std::uint32_t checksum = slot->checksum.load(std::memory_order_relaxed);
  const bool header_fits =
      vertex_count <= capacity_.max_vertices && triangle_count <= capacity_.max_triangles;
  if (header_fits) {
    // Plain copies of the payload: a racing write is detected by the sequence re-check below
    // (and, failing that, by the checksum), never returned.
    scratch_.vertices.resize(vertex_count);
    scratch_.triangles.resize(triangle_count);
    if (vertex_count > 0) {
      std::memcpy(static_cast<void*>(scratch_.vertices.data()), meshSlotVertices(slot),
                  std::size_t{vertex_count} * 3 * sizeof(double));
    }
    if (triangle_count > 0) {
      std::memcpy(static_cast<void*>(scratch_.triangles.data()),
                  meshSlotTriangles(slot, capacity_.max_vertices),
                  std::size_t{triangle_count} * 3 * sizeof(std::int32_t));
    }
  }
  std::atomic_thread_fence(std::memory_order_acquire);
  if (slot->sequence.load(std::memory_order_relaxed) != before) return CopyOutcome::kTorn;

  if (magic != kMeshSlotMagic) {
    error = "slot magic = " + hex(magic) + ", expected " + hex(kMeshSlotMagic);
    return CopyOutcome::kRejected;
  }
  if (format != kMeshFormatVersion) {
    error = "slot format_version = " + std::to_string(format) + ", expected " +
            std::to_string(kMeshFormatVersion);
    return CopyOutcome::kRejected;
  }
  if (vertex_count > capacity_.max_vertices) {
    error = "vertex_count = " + std::to_string(vertex_count) + " exceeds the capacity " +
            std::to_string(capacity_.max_vertices);
    return CopyOutcome::kRejected;
  }
  if (triangle_count > capacity_.max_triangles) {
    error = "triangle_count = " + std::to_string(triangle_count) + " exceeds the capacity " +
            std::to_string(capacity_.max_triangles);
    return CopyOutcome::kRejected;
  }
  const std::uint32_t computed =
      meshChecksum(version, vertex_count, triangle_count,
                   reinterpret_cast<const double*>(scratch_.vertices.data()),
                   reinterpret_cast<const std::int32_t*>(scratch_.triangles.data()));
  if (computed != checksum) {
    error = "checksum = " + hex(checksum) + " in the slot, but the payload's is " + hex(computed);
    return CopyOutcome::kRejected;
  }
  if (auto invalid = geometry::validateMesh(scratch_, limits_)) {
    error = *invalid;
    return CopyOutcome::kRejected;
  }
  return CopyOutcome::kCopied;
}

MeshPollResult MeshReader::poll(int attempts) {
  const auto* header = static_cast<const MeshChannelHeader*>(region_.data());
  MeshPollResult result;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    if (header->publish_count.load(std::memory_order_acquire) == 0) return result;
    const std::uint32_t slot_index = header->published_slot.load(std::memory_order_acquire);
    if (slot_index > 1) {
      if (reported_bad_slot_ == slot_index) return result;  // said once; a new value is news
      reported_bad_slot_ = slot_index;
      result.status = MeshPollStatus::kRejected;
      result.error = "published_slot = " + std::to_string(slot_index) + ", expected 0 or 1";
      ++rejected_;
      return result;
    }
    reported_bad_slot_.reset();
    const MeshSlotHeader* slot = meshSlot(region_.data(), slot_index, slot_bytes_);
    const std::uint64_t newest = slot->mesh_version.load(std::memory_order_acquire);
    if (newest == last_seen_version_ && !(slot->sequence.load(std::memory_order_acquire) & 1u)) {
      result.version = newest;
      return result;  // already accepted or rejected
    }
    std::uint64_t version = 0;
    std::string error;
    const CopyOutcome outcome = copySlot(slot_index, version, error);
    if (outcome == CopyOutcome::kTorn) {
      ++torn_retries_;
      continue;
    }
    result.version = version;
    if (version == last_seen_version_) return result;
    last_seen_version_ = version;
    if (outcome == CopyOutcome::kRejected) {
      result.status = MeshPollStatus::kRejected;
      result.error = "mesh version " + std::to_string(version) + " rejected: " + error;
      ++rejected_;
      return result;
    }
    last_good_.emplace(std::move(scratch_));
    scratch_ = {};
    last_good_version_ = version;
    result.status = MeshPollStatus::kAccepted;
    return result;
  }
  result.status = MeshPollStatus::kBusy;
  return result;
}

}  // namespace ius::ipc
