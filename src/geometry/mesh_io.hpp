#pragma once
// Mesh files as labs bring them: STL (binary and ASCII), Wavefront OBJ and PLY (ply_io.hpp), by
// extension or content. STL stores every triangle with its own three corners (a triangle soup):
// read as such, and welded at ingest (mesh_weld.hpp, tolerance from the board). OBJ: `v x y z`
// and `f` lines (indices 1-based or negative, `i/t/n` forms, polygons fan-triangulated); other
// lines are skipped. Every reader validates the result (validateMesh) and names the file, the
// line or triangle and the bad value; `mesh` is left unchanged on failure. Units are whatever
// the file has (usually mm for STL): the plausibility check names a likely unit error.
#include <optional>
#include <string>

#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

enum class StlFormat { kBinary, kAscii };

std::optional<std::string> readStl(const std::string& path, TriangleMesh& mesh,
                                   const MeshLimits& limits = {});
std::optional<std::string> readObj(const std::string& path, TriangleMesh& mesh,
                                   const MeshLimits& limits = {});
// .ply, .stl or .obj (case-insensitive); an unknown extension is an error naming it.
std::optional<std::string> readMesh(const std::string& path, TriangleMesh& mesh,
                                    const MeshLimits& limits = {});

// Writers, for tests and tools (STL writes each triangle's corners: a soup; floats).
std::optional<std::string> writeStl(const TriangleMesh& mesh, const std::string& path,
                                    StlFormat format = StlFormat::kBinary);
std::optional<std::string> writeObj(const TriangleMesh& mesh, const std::string& path);

}  // namespace ius::geometry
