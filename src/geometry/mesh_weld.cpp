#include "geometry/mesh_weld.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace ius::geometry {

namespace {

struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
    return static_cast<std::size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
  }
};

}  // namespace

WeldReport weldVertices(TriangleMesh& mesh, double tolerance_m) {
  WeldReport report;
  const double tolerance = std::max(tolerance_m, 0.0);
  const double cell = tolerance > 0.0 ? tolerance : 1.0;
  const double tolerance2 = tolerance * tolerance;
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, CellHash> grid;
  grid.reserve(mesh.vertices.size());
  std::vector<int> representative(mesh.vertices.size(), -1);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    const std::array<std::int64_t, 3> key = {static_cast<std::int64_t>(std::floor(p.x() / cell)),
                                             static_cast<std::int64_t>(std::floor(p.y() / cell)),
                                             static_cast<std::int64_t>(std::floor(p.z() / cell))};
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = grid.find({key[0] + dx, key[1] + dy, key[2] + dz});
          if (it == grid.end()) continue;
          for (const int other : it->second) {
            if ((mesh.vertices[static_cast<std::size_t>(other)] - p).squaredNorm() <= tolerance2) {
              found = other;
              break;
            }
          }
        }
      }
    }
    if (found >= 0) {
      representative[v] = found;
      ++report.merged_vertices;
    } else {
      representative[v] = static_cast<int>(v);
      grid[key].push_back(static_cast<int>(v));
    }
  }

  // Re-index the triangles; drop collapsed ones and duplicates (same vertex set).
  std::vector<Eigen::Vector3i> triangles;
  triangles.reserve(mesh.triangles.size());
  std::vector<std::array<int, 3>> seen;
  seen.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    Eigen::Vector3i welded;
    for (int k = 0; k < 3; ++k) welded[k] = representative[static_cast<std::size_t>(tri[k])];
    if (welded[0] == welded[1] || welded[1] == welded[2] || welded[2] == welded[0]) {
      ++report.collapsed_triangles;
      continue;
    }
    std::array<int, 3> sorted = {welded[0], welded[1], welded[2]};
    std::sort(sorted.begin(), sorted.end());
    seen.push_back(sorted);
    triangles.push_back(welded);
  }
  // Duplicates: sort an index by the vertex set and keep the first of each run.
  std::vector<std::size_t> order(triangles.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return seen[a] != seen[b] ? seen[a] < seen[b] : a < b;
  });
  std::vector<char> keep(triangles.size(), 1);
  for (std::size_t i = 1; i < order.size(); ++i) {
    if (seen[order[i]] == seen[order[i - 1]]) {
      keep[order[i]] = 0;
      ++report.duplicate_triangles;
    }
  }

  std::vector<int> new_index(mesh.vertices.size(), -1);
  TriangleMesh out;
  out.triangles.reserve(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!keep[t]) continue;
    Eigen::Vector3i tri;
    for (int k = 0; k < 3; ++k) {
      int& index = new_index[static_cast<std::size_t>(triangles[t][k])];
      if (index < 0) {
        index = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[static_cast<std::size_t>(triangles[t][k])]);
      }
      tri[k] = index;
    }
    out.triangles.push_back(tri);
  }
  report.unused_vertices = mesh.vertices.size() - report.merged_vertices - out.vertices.size();
  mesh = std::move(out);
  return report;
}

}  // namespace ius::geometry
