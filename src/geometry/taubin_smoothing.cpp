#include "geometry/taubin_smoothing.hpp"

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

namespace ius::geometry {

namespace {

// Each vertex's one-ring neighbours (CSR), and which vertices lie on a boundary edge (an edge of
// one triangle only).
struct Rings {
  std::vector<int> offsets, neighbours;
  std::vector<bool> boundary;
};

Rings buildRings(const TriangleMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  std::map<std::pair<int, int>, int> edge_uses;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++edge_uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  Rings rings;
  rings.boundary.assign(n, false);
  std::vector<int> degree(n, 0);
  for (const auto& [edge, uses] : edge_uses) {
    ++degree[static_cast<std::size_t>(edge.first)];
    ++degree[static_cast<std::size_t>(edge.second)];
    if (uses == 1) {
      rings.boundary[static_cast<std::size_t>(edge.first)] = true;
      rings.boundary[static_cast<std::size_t>(edge.second)] = true;
    }
  }
  rings.offsets.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) rings.offsets[v + 1] = rings.offsets[v] + degree[v];
  rings.neighbours.resize(static_cast<std::size_t>(rings.offsets[n]));
  std::vector<int> fill(rings.offsets.begin(), rings.offsets.end() - 1);
  for (const auto& [edge, uses] : edge_uses) {
    rings.neighbours[static_cast<std::size_t>(fill[static_cast<std::size_t>(edge.first)]++)] =
        edge.second;
    rings.neighbours[static_cast<std::size_t>(fill[static_cast<std::size_t>(edge.second)]++)] =
        edge.first;
  }
  return rings;
}

void umbrellaStep(const Rings& rings, double factor, std::vector<Eigen::Vector3d>& positions,
                  std::vector<Eigen::Vector3d>& scratch) {
  scratch = positions;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const int begin = rings.offsets[v], end = rings.offsets[v + 1];
    if (rings.boundary[v] || end == begin) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = begin; i < end; ++i)
      mean += scratch[static_cast<std::size_t>(rings.neighbours[static_cast<std::size_t>(i)])];
    mean /= static_cast<double>(end - begin);
    positions[v] = scratch[v] + factor * (mean - scratch[v]);
  }
}

}  // namespace

void taubinSmooth(TriangleMesh& mesh, const TaubinParams& params) {
  if (params.iterations <= 0 || mesh.triangles.empty()) return;
  const Rings rings = buildRings(mesh);
  std::vector<Eigen::Vector3d> scratch;
  for (int i = 0; i < params.iterations; ++i) {
    umbrellaStep(rings, params.lambda, mesh.vertices, scratch);
    umbrellaStep(rings, params.mu, mesh.vertices, scratch);
  }
}

}  // namespace ius::geometry
