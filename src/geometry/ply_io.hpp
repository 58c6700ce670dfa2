#pragma once
// PLY (Stanford polygon format) reading and writing, so meshes move between perception, the
// simulator, tests and MeshLab. Writing: vertices as double x, y, z and faces as
// `list uchar int vertex_indices`, ASCII or binary little-endian. Reading: ASCII and binary
// little-endian; any scalar property types; extra vertex/face properties and other elements are
// skipped; polygons are fan-triangulated. The read mesh is validated (see validateMesh).
#include <optional>
#include <string>

#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

enum class PlyFormat { kAscii, kBinaryLittleEndian };

// Returns std::nullopt on success, otherwise why the file could not be written.
std::optional<std::string> writePly(const TriangleMesh& mesh, const std::string& path,
                                    PlyFormat format = PlyFormat::kBinaryLittleEndian);

// Returns std::nullopt on success (and fills `mesh`), otherwise a message naming the file, the
// header line or element and the bad value. `mesh` is left unchanged on failure.
std::optional<std::string> readPly(const std::string& path, TriangleMesh& mesh,
                                   const MeshLimits& limits = {});

}  // namespace ius::geometry
