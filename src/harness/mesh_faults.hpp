#pragma once
// The meshes a mesh-fault scenario publishes, made from the simulator's phantom (the dome on the
// table): the good one, ones the channel must reject (NaN, bad index; wrong size and torn
// writes are corruptions of the published slot, see corruptPublishedSlot), and ones that pass
// validation but make no sense (flipped, wall, tiny, closed, soup, wrong units, pieces, far).
#include <string>

#include "geometry/triangle_mesh.hpp"
#include "ipc/mesh_channel.hpp"

namespace ius::harness {

// `kind`: dome nan bad_index flipped wall tiny closed soup wrong_units pieces moved_far raised
// (the dome lifted by raise_m). Throws std::invalid_argument for another kind.
geometry::TriangleMesh faultyMesh(const geometry::TriangleMesh& dome, const std::string& kind,
                                  double raise_m = 0.008);

// Corrupts the writer's published slot in place: "wrong_size" (vertex count over capacity),
// "torn" (the slot's sequence odd, as if caught mid-write; `on` false completes the write).
void corruptPublishedSlot(ipc::MeshWriter& writer, const std::string& kind, bool on = true);

}  // namespace ius::harness
