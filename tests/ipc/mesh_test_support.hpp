#pragma once
// Meshes whose every vertex and triangle follow from one number, so a torn copy (parts of two
// meshes) is recognisable.
#include <cmath>
#include <cstdint>

#include "geometry/triangle_mesh.hpp"

namespace ius::ipc::testing {

// A (n x n)-vertex grid in z = k * 1e-6 m, n = 8 + k % 5.
inline geometry::TriangleMesh gridMeshFor(std::uint64_t k) {
  const int n = 8 + static_cast<int>(k % 5);
  geometry::TriangleMesh mesh;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) mesh.vertices.emplace_back(0.01 * i, 0.01 * j, 1e-6 * double(k));
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i;
      mesh.triangles.emplace_back(a, a + 1, a + n + 1);
      mesh.triangles.emplace_back(a, a + n + 1, a + n);
    }
  }
  return mesh;
}

inline bool sameMesh(const geometry::TriangleMesh& a, const geometry::TriangleMesh& b) {
  return a.vertices == b.vertices && a.triangles == b.triangles;
}

// True if `mesh` is exactly gridMeshFor(k) for the k its first vertex encodes.
inline bool isConsistentGrid(const geometry::TriangleMesh& mesh, std::uint64_t* k_out = nullptr) {
  if (mesh.vertices.empty()) return false;
  const auto k = static_cast<std::uint64_t>(std::llround(mesh.vertices[0].z() * 1e6));
  if (k_out) *k_out = k;
  const geometry::TriangleMesh expected = gridMeshFor(k);
  return sameMesh(mesh, expected);
}

}  // namespace ius::ipc::testing
