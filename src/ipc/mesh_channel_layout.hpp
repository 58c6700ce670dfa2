#pragma once
// The bytes of the mesh channel in shared memory (shared by writer, reader and tests that
// corrupt it on purpose). One channel header, then two slots; each slot is a slot header, then
// max_vertices * 3 doubles, then max_triangles * 3 int32 indices.
//
// Double buffering: the writer always fills the slot that is not published, then publishes it.
// A slot is also guarded by its own sequence counter (odd while written), so a slow reader that
// is lapped by two publishes notices and retries instead of returning a torn mesh. The checksum
// covers version, counts and the payload, and catches what the sequence cannot (a writer that
// crashed mid-copy, memory scribbles).
//
// Every channel carries a random nonce written once at creation: a reader that finds another
// nonce (a writer re-initialised the region in place) or another object under the name (a
// writer restarted: unlinked and recreated it, see SharedMemoryRegion) reopens the channel.
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace ius::ipc {

inline constexpr std::uint64_t kMeshChannelMagic = 0x3148534D53535549ULL;  // "IUSSMSH1"
inline constexpr std::uint64_t kMeshSlotMagic = 0x544F4C5348534D49ULL;     // "IMSHSLOT"
inline constexpr std::uint32_t kMeshFormatVersion = 2;                     // 2: channel_nonce

// Compile-time bound on a channel's capacity (perception meshes are decimated below it).
inline constexpr std::uint32_t kMeshMaxVerticesBound = 200'000;
inline constexpr std::uint32_t kMeshMaxTrianglesBound = 400'000;

struct MeshCapacity {
  std::uint32_t max_vertices = kMeshMaxVerticesBound;
  std::uint32_t max_triangles = kMeshMaxTrianglesBound;
};

struct MeshChannelHeader {
  std::atomic<std::uint64_t> magic;
  std::atomic<std::uint32_t> format_version;
  std::atomic<std::uint32_t> max_vertices;
  std::atomic<std::uint32_t> max_triangles;
  std::atomic<std::uint32_t> published_slot;  // 0 or 1
  std::atomic<std::uint64_t> publish_count;   // 0: nothing published yet
  std::atomic<std::uint64_t> slot_bytes;      // stride between slots
  std::atomic<std::uint64_t> channel_nonce;   // random, fixed at creation; never 0
};

struct alignas(64) MeshSlotHeader {
  std::atomic<std::uint64_t> sequence;  // odd while the writer fills the slot
  std::atomic<std::uint64_t> magic;
  std::atomic<std::uint32_t> format_version;
  std::atomic<std::uint32_t> vertex_count;
  std::atomic<std::uint64_t> mesh_version;  // increases with every publish, starts at 1
  std::atomic<std::uint32_t> triangle_count;
  std::atomic<std::uint32_t> checksum;  // meshChecksum() of what follows
};

inline std::size_t meshSlotBytes(const MeshCapacity& capacity) {
  const std::size_t bytes = sizeof(MeshSlotHeader) +
                            std::size_t{capacity.max_vertices} * 3 * sizeof(double) +
                            std::size_t{capacity.max_triangles} * 3 * sizeof(std::int32_t);
  return (bytes + 63) / 64 * 64;
}

inline std::size_t meshChannelBytes(const MeshCapacity& capacity) {
  return (sizeof(MeshChannelHeader) + 63) / 64 * 64 + 2 * meshSlotBytes(capacity);
}

// The slot's base address and its payload arrays.
inline MeshSlotHeader* meshSlot(void* base, std::uint32_t slot, std::size_t slot_bytes) {
  auto* bytes = static_cast<unsigned char*>(base) + (sizeof(MeshChannelHeader) + 63) / 64 * 64;
  return reinterpret_cast<MeshSlotHeader*>(bytes + slot * slot_bytes);
}
inline double* meshSlotVertices(MeshSlotHeader* slot) {
  return reinterpret_cast<double*>(reinterpret_cast<unsigned char*>(slot) + sizeof(MeshSlotHeader));
}
inline std::int32_t* meshSlotTriangles(MeshSlotHeader* slot, std::uint32_t max_vertices) {
  return reinterpret_cast<std::int32_t*>(meshSlotVertices(slot) + std::size_t{max_vertices} * 3);
}

// CRC-32 over (mesh_version, vertex_count, triangle_count, vertices, triangles).
std::uint32_t meshChecksum(std::uint64_t mesh_version, std::uint32_t vertex_count,
                           std::uint32_t triangle_count, const double* vertices,
                           const std::int32_t* triangles) noexcept;

}  // namespace ius::ipc
