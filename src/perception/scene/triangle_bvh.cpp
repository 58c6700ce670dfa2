#include "perception/scene/triangle_bvh.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ius::perception {
namespace {

constexpr int kLeafSize = 4;

// Moller-Trumbore; returns t or +inf.
double rayTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-18) return std::numeric_limits<double>::infinity();
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return std::numeric_limits<double>::infinity();
  return e2.dot(q) * inv;
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

bool rayBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Vector3f& o,
            const Eigen::Vector3f& inv_d, float t_max, float& t_enter) {
  float t0 = 0.0f, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    float a = (lo[k] - o[k]) * inv_d[k];
    float b = (hi[k] - o[k]) * inv_d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  t_enter = t0;
  return t0 <= t1 * 1.00001f;
}

double boxDistanceSquared(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                          const Eigen::Vector3d& p) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({0.0, lo[k] - p[k], p[k] - hi[k]});
    d2 += e * e;
  }
  return d2;
}

}  // namespace

TriangleBvh::TriangleBvh(const Mesh& mesh) : mesh_(mesh) {
  if (mesh_.triangles.empty() || mesh_.vertices.empty()) {
    throw std::invalid_argument("TriangleBvh: the mesh has no triangles");
  }
  const int n = static_cast<int>(mesh_.triangles.size());
  const int nv = static_cast<int>(mesh_.vertices.size());
  std::vector<Eigen::Vector3f> centroids(static_cast<size_t>(n));
  normals_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3i& t = mesh_.triangles[i];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv) {
        throw std::invalid_argument("TriangleBvh: triangle " + std::to_string(i) +
                                    " has vertex index " + std::to_string(t[k]) + " outside [0, " +
                                    std::to_string(nv) + ")");
      }
    }
    const Eigen::Vector3d& a = mesh_.vertices[t[0]];
    const Eigen::Vector3d& b = mesh_.vertices[t[1]];
    const Eigen::Vector3d& c = mesh_.vertices[t[2]];
    centroids[i] = ((a + b + c) / 3.0).cast<float>();
    const Eigen::Vector3d nrm = (b - a).cross(c - a);
    normals_[i] = nrm.norm() > 0 ? Eigen::Vector3d(nrm.normalized()) : Eigen::Vector3d::UnitZ();
  }
  order_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order_[i] = i;
  nodes_.reserve(static_cast<size_t>(2 * n / kLeafSize + 2));
  build(0, n, centroids);
}

int TriangleBvh::build(int begin, int end, std::vector<Eigen::Vector3f>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  Eigen::Vector3f clo = lo, chi = hi;
  for (int i = begin; i < end; ++i) {
    const Eigen::Vector3i& t = mesh_.triangles[order_[i]];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f v = mesh_.vertices[t[k]].cast<float>();
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    clo = clo.cwiseMin(centroids[order_[i]]);
    chi = chi.cwiseMax(centroids[order_[i]]);
  }
  // Pad by a float ulp-scale margin so that double-precision hits on faces are never culled.
  const Eigen::Vector3f pad = Eigen::Vector3f::Constant(1e-6f);
  nodes_[index].lo = lo - pad;
  nodes_[index].hi = hi + pad;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  build(begin, mid, centroids);
  const int right = build(mid, end, centroids);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

RayHit TriangleBvh::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                              double t_min, double t_max) const {
  RayHit best;
  best.t = t_max;
  const Eigen::Vector3f o = origin.cast<float>();
  Eigen::Vector3f inv_d;
  for (int k = 0; k < 3; ++k) {
    const double dk = direction[k];
    inv_d[k] = static_cast<float>(std::abs(dk) > 1e-30 ? 1.0 / dk : 1e30);
  }
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    float t_enter = 0.0f;
    const float limit = best.t < 1e30 ? static_cast<float>(best.t) : 1e30f;
    if (!rayBox(node.lo, node.hi, o, inv_d, limit, t_enter)) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const Eigen::Vector3i& tri = mesh_.triangles[order_[i]];
        const double t = rayTriangle(origin, direction, mesh_.vertices[tri[0]],
                                     mesh_.vertices[tri[1]], mesh_.vertices[tri[2]]);
        if (t > t_min && t < best.t) {
          best.t = t;
          best.triangle = order_[i];
        }
      }
    } else {
      const int self = static_cast<int>(&node - nodes_.data());
      // Push the far child first so that the near one is visited first.
      const int left = self + 1, right = node.first;
      const int axis_near = direction[0] != 0 ? 0 : 1;
      const bool left_first = (nodes_[left].lo[axis_near] <= nodes_[right].lo[axis_near]) ==
                              (direction[axis_near] >= 0);
      if (top + 2 > 64) continue;
      stack[top++] = left_first ? right : left;
      stack[top++] = left_first ? left : right;
    }
  }
  if (best.triangle < 0) best.t = std::numeric_limits<double>::infinity();
  return best;
}

ClosestPoint TriangleBvh::closest(const Eigen::Vector3d& query) const {
  ClosestPoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (boxDistanceSquared(node.lo, node.hi, query) >= best_d2) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const Eigen::Vector3i& tri = mesh_.triangles[order_[i]];
        const Eigen::Vector3d p = closestOnTriangle(query, mesh_.vertices[tri[0]],
                                                    mesh_.vertices[tri[1]], mesh_.vertices[tri[2]]);
        const double d2 = (p - query).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best.point = p;
          best.triangle = order_[i];
        }
      }
    } else {
      const int self = static_cast<int>(&node - nodes_.data());
      const int left = self + 1, right = node.first;
      const double dl = boxDistanceSquared(nodes_[left].lo, nodes_[left].hi, query);
      const double dr = boxDistanceSquared(nodes_[right].lo, nodes_[right].hi, query);
      if (top + 2 > 64) continue;
      if (dl < dr) {
        stack[top++] = right;
        stack[top++] = left;
      } else {
        stack[top++] = left;
        stack[top++] = right;
      }
    }
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace ius::perception
