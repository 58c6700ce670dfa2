#include "control/surface/scan_region.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

namespace ius::surface {

namespace {

using geometry::TriangleMesh;

std::string format(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

const Eigen::Vector3d& corner(const TriangleMesh& mesh, std::size_t t, int k) {
  return mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][k])];
}

// Closest point on triangle (a, b, c) to p (Ericson 5.1.5), distance only.
double squaredDistanceToTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (ap - ab * (d1 / (d1 - d3))).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (ap - ac * (d2 / (d2 - d6))).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (bp - (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))).squaredNorm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (ap - ab * (vb * denom) - ac * (vc * denom)).squaredNorm();
}

// Triangles sharing an edge with each triangle (CSR), from sorted half-edges.
void triangleNeighbours(const TriangleMesh& mesh, std::vector<int>& offsets,
                        std::vector<int>& neighbours) {
  const std::size_t m = mesh.triangles.size();
  struct HalfEdge {
    std::uint64_t key;
    std::uint32_t triangle;
  };
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * m);
  for (std::size_t t = 0; t < m; ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(mesh.triangles[t][k]);
      const auto b = static_cast<std::uint64_t>(mesh.triangles[t][(k + 1) % 3]);
      half_edges.push_back(
          {(std::min(a, b) << 32) | std::max(a, b), static_cast<std::uint32_t>(t)});
    }
  }
  std::sort(half_edges.begin(), half_edges.end(),
            [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i;
    while (j < half_edges.size() && half_edges[j].key == half_edges[i].key) ++j;
    for (std::size_t a = i; a < j; ++a) {
      for (std::size_t b = i; b < j; ++b) {
        if (a != b) pairs.emplace_back(half_edges[a].triangle, half_edges[b].triangle);
      }
    }
    i = j;
  }
  offsets.assign(m + 1, 0);
  for (const auto& [t, u] : pairs) ++offsets[static_cast<std::size_t>(t) + 1];
  for (std::size_t t = 0; t < m; ++t) offsets[t + 1] += offsets[t];
  neighbours.resize(pairs.size());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (const auto& [t, u] : pairs)
    neighbours[static_cast<std::size_t>(fill[static_cast<std::size_t>(t)]++)] = u;
}

// Triangles reachable from `seed` through triangles that `accept`.
template <typename Accept>
std::vector<char> flood(std::size_t m, int seed, const std::vector<int>& offsets,
                        const std::vector<int>& neighbours, Accept accept) {
  std::vector<char> in(m, 0);
  std::vector<int> stack{seed};
  in[static_cast<std::size_t>(seed)] = 1;
  while (!stack.empty()) {
    const int t = stack.back();
    stack.pop_back();
    for (int i = offsets[static_cast<std::size_t>(t)]; i < offsets[static_cast<std::size_t>(t) + 1];
         ++i) {
      const int u = neighbours[static_cast<std::size_t>(i)];
      if (in[static_cast<std::size_t>(u)] || !accept(static_cast<std::size_t>(u))) continue;
      in[static_cast<std::size_t>(u)] = 1;
      stack.push_back(u);
    }
  }
  return in;
}

}  // namespace

std::optional<std::string> cutScanRegion(const TriangleMesh& mesh, const ScanRegionParams& params,
                                         ScanRegion& region) {
  if (!params.origin.allFinite()) return std::string("scan region: origin is not finite");
  if (!(params.radius_m > 0.0)) {
    return "scan region: radius_m = " + format(params.radius_m) + ": expected > 0";
  }
  if (!(params.max_angle_deg > 0.0 && params.max_angle_deg <= 180.0)) {
    return "scan region: max_angle_deg = " + format(params.max_angle_deg) +
           ": expected in (0, 180]";
  }
  if (params.facing && !(params.facing->allFinite() && params.facing->norm() > 1e-12)) {
    return std::string("scan region: facing is not a direction");
  }
  const std::size_t m = mesh.triangles.size();
  std::vector<Eigen::Vector3d> normal(m), centroid(m);
  std::vector<double> area(m);
  int seed = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < m; ++t) {
    const Eigen::Vector3d& a = corner(mesh, t, 0);
    const Eigen::Vector3d cross = (corner(mesh, t, 1) - a).cross(corner(mesh, t, 2) - a);
    area[t] = 0.5 * cross.norm();
    normal[t] = cross.normalized();
    centroid[t] = (a + corner(mesh, t, 1) + corner(mesh, t, 2)) / 3.0;
    const double d =
        squaredDistanceToTriangle(params.origin, a, corner(mesh, t, 1), corner(mesh, t, 2));
    if (d < best) {
      best = d;
      seed = static_cast<int>(t);
    }
  }
  std::vector<int> offsets, neighbours;
  triangleNeighbours(mesh, offsets, neighbours);

  Eigen::Vector3d facing;
  if (params.facing) {
    facing = params.facing->normalized();
  } else {
    // The mean normal of the connected patch around the origin: the side the origin is on.
    const double r2 = params.facing_radius_m * params.facing_radius_m;
    const std::vector<char> near = flood(m, seed, offsets, neighbours, [&](std::size_t t) {
      return (centroid[t] - params.origin).squaredNorm() <= r2;
    });
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t t = 0; t < m; ++t) {
      if (near[t]) sum += area[t] * normal[t];
    }
    if (sum.norm() < 1e-30) return std::string("scan region: no facing direction at the origin");
    facing = sum.normalized();
  }
  const double min_cos = std::cos(params.max_angle_deg * M_PI / 180.0) - 1e-12;
  const double r2 = params.radius_m * params.radius_m;
  auto accept = [&](std::size_t t) {
    return (centroid[t] - params.origin).squaredNorm() <= r2 && normal[t].dot(facing) >= min_cos;
  };
  if (!accept(static_cast<std::size_t>(seed)) &&
      normal[static_cast<std::size_t>(seed)].dot(facing) < min_cos) {
    return "scan region: the triangle under the origin faces " +
           format(std::acos(
                      std::clamp(normal[static_cast<std::size_t>(seed)].dot(facing), -1.0, 1.0)) *
                  180.0 / M_PI) +
           " deg away from the facing direction (max_angle_deg " + format(params.max_angle_deg) +
           ")";
  }
  const std::vector<char> in = flood(m, seed, offsets, neighbours, accept);

  region = ScanRegion{};
  region.facing = facing;
  std::vector<int> new_index(mesh.vertices.size(), -1);
  for (std::size_t t = 0; t < m; ++t) {
    if (!in[t]) {
      ++region.dropped_triangles;
      continue;
    }
    Eigen::Vector3i tri;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      int& index = new_index[static_cast<std::size_t>(v)];
      if (index < 0) {
        index = static_cast<int>(region.mesh.vertices.size());
        region.mesh.vertices.push_back(mesh.vertices[static_cast<std::size_t>(v)]);
        region.source_vertex.push_back(v);
      }
      tri[k] = index;
    }
    region.mesh.triangles.push_back(tri);
    region.source_triangle.push_back(static_cast<int>(t));
  }
  return std::nullopt;
}

}  // namespace ius::surface
