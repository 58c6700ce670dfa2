#pragma once
// Colour on the fused mesh: per-vertex RGB sampled from a TsdfVolume that fused colour, and a
// coloured PLY writer (geometry/ply_io writes geometry only; its reader skips the colour
// properties, so files written here read back there as plain meshes).
//
// PLY layout: `element vertex N` with `property double x/y/z` and `property uchar
// red/green/blue`, `element face M` with `property list uchar int vertex_indices`; ASCII or
// binary little-endian.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "perception/core/mesh.hpp"
#include "perception/fusion/tsdf_volume.hpp"

namespace ius::perception {

using VertexColours = std::vector<std::array<std::uint8_t, 3>>;  // RGB per vertex

// Trilinear blend of the colours of the observed voxels around each vertex (base frame);
// (0, 0, 0) where none is observed. Empty if the volume holds no colour.
VertexColours sampleVertexColours(const TsdfVolume& volume, const Mesh& mesh);

// Returns std::nullopt on success, else why not (naming the file, or the size mismatch).
std::optional<std::string> writeColouredPly(const Mesh& mesh, const VertexColours& rgb,
                                            const std::string& path, bool binary = true);

}  // namespace ius::perception
