// Fuzz target: the PLY reader (geometry/ply_io.hpp readPly), ASCII and binary, with the default
// limits. Oracle: success with a mesh that passes validateMesh, or an error message with the mesh
// untouched.
#include <cstdlib>

#include "fuzz_support.hpp"
#include "geometry/ply_io.hpp"
#include "geometry/triangle_mesh.hpp"

using namespace ius;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = (fuzz::scratchDir() / "mesh.ply").string();
  fuzz::writeFile(path, data, size);
  geometry::TriangleMesh mesh;
  const std::optional<std::string> error = geometry::readPly(path, mesh);
  if (error) {
    if (error->empty() || !mesh.vertices.empty() || !mesh.triangles.empty()) std::abort();
  } else if (geometry::validateMesh(mesh)) {
    std::abort();
  }
  return 0;
}
