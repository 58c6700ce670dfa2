#include "geometry/loop_subdivision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ius::geometry {

namespace {

struct HalfEdge {
  std::uint64_t key;
  std::uint32_t triangle;
  std::uint8_t slot;  // edge (v_slot, v_slot+1) of the triangle
};

std::uint64_t edgeKey(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

}  // namespace

double meanEdgeLength(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return 0.0;
  double sum = 0.0;
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      sum += (mesh.vertices[static_cast<std::size_t>(tri[k])] -
              mesh.vertices[static_cast<std::size_t>(tri[(k + 1) % 3])])
                 .norm();
    }
  }
  return sum / static_cast<double>(3 * mesh.triangles.size());
}

TriangleMesh loopSubdivide(const TriangleMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  const std::size_t m = mesh.triangles.size();
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * m);
  for (std::size_t t = 0; t < m; ++t) {
    for (int k = 0; k < 3; ++k) {
      half_edges.push_back({edgeKey(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]),
                            static_cast<std::uint32_t>(t), static_cast<std::uint8_t>(k)});
    }
  }
  std::sort(half_edges.begin(), half_edges.end(),
            [](const HalfEdge& a, const HalfEdge& b) { return a.key < b.key; });

  TriangleMesh out;
  out.vertices.reserve(n + half_edges.size() / 2 + 16);
  out.vertices.resize(n);
  std::vector<Eigen::Vector3i> triangle_edge_vertex(m, Eigen::Vector3i::Constant(-1));
  // Per vertex: sum and count of its neighbours across smooth edges, and of its crease edges.
  std::vector<Eigen::Vector3d> neighbour_sum(n, Eigen::Vector3d::Zero());
  std::vector<int> neighbour_count(n, 0);
  std::vector<Eigen::Vector3d> crease_sum(n, Eigen::Vector3d::Zero());
  std::vector<int> crease_count(n, 0);
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i;
    while (j < half_edges.size() && half_edges[j].key == half_edges[i].key) ++j;
    const int a = static_cast<int>(half_edges[i].key >> 32);
    const int b = static_cast<int>(half_edges[i].key & 0xffffffffu);
    const Eigen::Vector3d& pa = mesh.vertices[static_cast<std::size_t>(a)];
    const Eigen::Vector3d& pb = mesh.vertices[static_cast<std::size_t>(b)];
    Eigen::Vector3d odd;
    if (j - i == 2) {
      // Interior edge: 3/8 of its ends, 1/8 of the two opposite corners.
      Eigen::Vector3d opposite = Eigen::Vector3d::Zero();
      for (std::size_t k = i; k < j; ++k) {
        const Eigen::Vector3i& tri = mesh.triangles[half_edges[k].triangle];
        opposite += mesh.vertices[static_cast<std::size_t>(tri[(half_edges[k].slot + 2) % 3])];
      }
      odd = 0.375 * (pa + pb) + 0.125 * opposite;
      neighbour_sum[static_cast<std::size_t>(a)] += pb;
      neighbour_sum[static_cast<std::size_t>(b)] += pa;
      ++neighbour_count[static_cast<std::size_t>(a)];
      ++neighbour_count[static_cast<std::size_t>(b)];
    } else {
      odd = 0.5 * (pa + pb);  // crease: boundary or non-manifold
      crease_sum[static_cast<std::size_t>(a)] += pb;
      crease_sum[static_cast<std::size_t>(b)] += pa;
      ++crease_count[static_cast<std::size_t>(a)];
      ++crease_count[static_cast<std::size_t>(b)];
    }
    const int index = static_cast<int>(out.vertices.size());
    out.vertices.push_back(odd);
    for (std::size_t k = i; k < j; ++k) {
      triangle_edge_vertex[half_edges[k].triangle][half_edges[k].slot] = index;
    }
    i = j;
  }
  for (std::size_t v = 0; v < n; ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    if (crease_count[v] == 2) {
      out.vertices[v] = 0.75 * p + 0.125 * crease_sum[v];
    } else if (crease_count[v] == 0 && neighbour_count[v] >= 3) {
      const double valence = neighbour_count[v];
      const double c = 0.375 + 0.25 * std::cos(2.0 * M_PI / valence);
      const double beta = (0.625 - c * c) / valence;
      out.vertices[v] = (1.0 - valence * beta) * p + beta * neighbour_sum[v];
    } else {
      out.vertices[v] = p;  // a corner of creases, or a pinched vertex: kept
    }
  }
  out.triangles.reserve(4 * m);
  for (std::size_t t = 0; t < m; ++t) {
    const Eigen::Vector3i& v = mesh.triangles[t];
    const Eigen::Vector3i& e = triangle_edge_vertex[t];  // e[k] on edge (v_k, v_k+1)
    out.triangles.emplace_back(v[0], e[0], e[2]);
    out.triangles.emplace_back(v[1], e[1], e[0]);
    out.triangles.emplace_back(v[2], e[2], e[1]);
    out.triangles.emplace_back(e[0], e[1], e[2]);
  }
  return out;
}

TriangleMesh subdivideToEdgeLength(TriangleMesh mesh, double max_edge_m, int max_levels,
                                   std::size_t max_triangles, int* levels) {
  int applied = 0;
  if (max_edge_m > 0.0) {
    while (applied < max_levels && 4 * mesh.triangles.size() <= max_triangles &&
           meanEdgeLength(mesh) > max_edge_m) {
      mesh = loopSubdivide(mesh);
      ++applied;
    }
  }
  if (levels) *levels = applied;
  return mesh;
}

}  // namespace ius::geometry
