#pragma once
// Topology helpers for the geometry tests.
#include <algorithm>
#include <map>
#include <utility>

#include "geometry/triangle_mesh.hpp"

namespace ius::geometry::test {

// Number of triangles using each undirected edge.
inline std::map<std::pair<int, int>, int> edgeUse(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> use;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  }
  return use;
}

inline int boundaryEdgeCount(const TriangleMesh& mesh) {
  int count = 0;
  for (const auto& [edge, n] : edgeUse(mesh)) count += (n == 1);
  return count;
}

inline Eigen::Vector3d faceNormal(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  const auto& a = mesh.vertices[static_cast<std::size_t>(t[0])];
  const auto& b = mesh.vertices[static_cast<std::size_t>(t[1])];
  const auto& c = mesh.vertices[static_cast<std::size_t>(t[2])];
  return (b - a).cross(c - a).normalized();
}

}  // namespace ius::geometry::test
