// Fuzz target: the mesh channel reader (ipc/mesh_channel.hpp) on arbitrary shared-region bytes.
// A writer makes a small channel (32 vertices, 48 triangles) and publishes two plane meshes, so
// both slots hold a valid mesh; each input then rewrites the region:
//   byte 0, bit 0: overlay: the rest of the input replaces the region from offset 0;
//           else patches: (offset u16, length u8, bytes) records applied to the image;
//   byte 0, bit 1: recompute both slots' checksums afterwards (so the payload reaches
//           validateMesh instead of stopping at the checksum);
// then a new MeshReader opens the region and polls it, as ius-control's mesh ingest does.
// Oracle: the reader opens or throws IpcError; an accepted mesh fits the capacity and passes
// validateMesh; a rejection names what was wrong.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "geometry/mesh_generators.hpp"
#include "ipc/mesh_channel.hpp"
#include "ipc/mesh_channel_layout.hpp"

using namespace ius;

namespace {

constexpr ipc::MeshCapacity kCapacity{32, 48};

struct Channel {
  std::string name = "/ius-fuzz-mesh-" + std::to_string(getpid());
  ipc::MeshWriter writer{name, kCapacity};
  std::vector<unsigned char> pristine;
  Channel() {
    geometry::PlaneParams plane;
    plane.divisions_x = 4;  // 25 vertices, 32 triangles
    plane.divisions_y = 4;
    if (writer.publish(geometry::makePlane(plane)) || writer.publish(geometry::makePlane(plane))) {
      std::abort();
    }
    const auto* bytes = static_cast<const unsigned char*>(writer.rawRegion());
    pristine.assign(bytes, bytes + ipc::meshChannelBytes(kCapacity));
  }
};

Channel& channel() {
  static Channel made;
  return made;
}

void fixChecksums(unsigned char* region) {
  const std::size_t slot_bytes = ipc::meshSlotBytes(kCapacity);
  for (std::uint32_t s = 0; s < 2; ++s) {
    ipc::MeshSlotHeader* slot = ipc::meshSlot(region, s, slot_bytes);
    const std::uint32_t vertices = slot->vertex_count.load();
    const std::uint32_t triangles = slot->triangle_count.load();
    if (vertices > kCapacity.max_vertices || triangles > kCapacity.max_triangles) continue;
    slot->checksum.store(ipc::meshChecksum(slot->mesh_version.load(), vertices, triangles,
                                           ipc::meshSlotVertices(slot),
                                           ipc::meshSlotTriangles(slot, kCapacity.max_vertices)));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Channel& ch = channel();
  auto* region = static_cast<unsigned char*>(ch.writer.rawRegion());
  const std::size_t region_bytes = ch.pristine.size();
  std::memcpy(region, ch.pristine.data(), region_bytes);
  fuzz::ByteReader in(data, size);
  const std::uint8_t mode = in.u8();
  if (mode & 0x01) {
    const std::size_t n = std::min(in.remaining(), region_bytes);
    in.bytes(region, n);
  } else {
    while (!in.empty()) {
      const std::size_t offset = in.u16() % region_bytes;
      const std::size_t length = std::min<std::size_t>(in.u8(), region_bytes - offset);
      in.bytes(region + offset, length);
    }
  }
  if (mode & 0x02) fixChecksums(region);

  try {
    ipc::MeshReader reader(ch.name);
    for (int i = 0; i < 2; ++i) {
      const ipc::MeshPollResult result = reader.poll();
      if (result.status == ipc::MeshPollStatus::kRejected && result.error.empty()) std::abort();
      if (result.status == ipc::MeshPollStatus::kAccepted) {
        const geometry::TriangleMesh& mesh = *reader.lastGood();
        if (mesh.vertices.size() > kCapacity.max_vertices ||
            mesh.triangles.size() > kCapacity.max_triangles || geometry::validateMesh(mesh)) {
          std::abort();
        }
      }
    }
    (void)reader.checkChannel();
  } catch (const ipc::IpcError& error) {
    if (std::string_view(error.what()).empty()) std::abort();
  }
  return 0;
}
