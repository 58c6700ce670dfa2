#include "control/surface/closest_point.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace ius::surface {

namespace {

using Vec3 = Eigen::Vector3d;
using Node = fcl::BVNode<fcl::OBBRSS<double>>;

// Lower bound of the squared distance from p to anything inside the node: the exact squared
// distance from p to the node's oriented box (the OBB of FCL's OBBRSS; axis columns are the
// box axes).
[[gnu::always_inline]] inline double boundSquared(const Node& node, const Vec3& p) {
  const fcl::OBB<double>& box = node.bv.obb;
  const Vec3 local = box.axis.transpose() * (p - box.To);
  return (local.cwiseAbs() - box.extent).cwiseMax(0.0).squaredNorm();
}

// FCL's node layout (BVNodeBase): first_child >= 0 for an internal node (children
// first_child and first_child + 1); a leaf stores -(primitive + 1). Read inline: FCL's
// isLeaf() and primitiveId() are out-of-line calls.
inline bool isLeaf(const Node& node) {
  return node.first_child < 0;
}
inline int leafTriangle(const Node& node) {
  return -(node.first_child + 1);
}

inline const Vec3& corner(const SurfaceModel& model, int t, int k) {
  return model.mesh
      .vertices[static_cast<std::size_t>(model.mesh.triangles[static_cast<std::size_t>(t)][k])];
}

// Derivatives with respect to p of the fields interpolated over the mesh (vertex normals m,
// chart directions u, chart coordinates s), accumulated over one or more faces.
struct FieldDerivatives {
  Eigen::Matrix3d dm = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d du = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 2, 3> ds = Eigen::Matrix<double, 2, 3>::Zero();
};

// Adds weight x the derivatives of the linear interpolants over triangle t for a closest point
// moving inside it: grad lambda_k = n x (v_k+2 - v_k+1) / (2A).
void addFaceDerivatives(const SurfaceModel& model, int t, double weight, FieldDerivatives& out) {
  const Eigen::Vector3i& tri = model.mesh.triangles[static_cast<std::size_t>(t)];
  const Vec3 v[3] = {corner(model, t, 0), corner(model, t, 1), corner(model, t, 2)};
  const Vec3 n2a = (v[1] - v[0]).cross(v[2] - v[0]);  // normal * twice the area
  const double scale = weight / n2a.squaredNorm();
  for (int k = 0; k < 3; ++k) {
    const Eigen::RowVector3d gradient =
        (n2a.cross(v[(k + 2) % 3] - v[(k + 1) % 3]) * scale).transpose();
    const std::size_t vk = static_cast<std::size_t>(tri[k]);
    out.dm.noalias() += model.orientation_normals[vk] * gradient;
    out.du.noalias() += model.chart.direction1[vk] * gradient;
    out.ds.noalias() += model.chart.s[vk] * gradient;
  }
}

// |a - b|^2 of unit vectors, 4 sin^2(angle / 2): zero where they agree and increasing with the
// angle up to pi, which is all the blending weights below need, without a trigonometric call.
inline double chordSquared(const Vec3& a, const Vec3& b) { return (a - b).squaredNorm(); }

}  // namespace

TriangleClosestPoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                            const Vec3& c) noexcept {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Vec3(1, 0, 0), SurfaceFeature::kVertex, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Vec3(0, 1, 0), SurfaceFeature::kVertex, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, Vec3(1 - v, v, 0), SurfaceFeature::kEdge, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Vec3(0, 0, 1), SurfaceFeature::kVertex, 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, Vec3(1 - w, 0, w), SurfaceFeature::kEdge, 2};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), Vec3(0, 1 - w, w), SurfaceFeature::kEdge, 1};
  }
  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator;
  const double w = vc * denominator;
  return {a + v * ab + w * ac, Vec3(1 - v - w, v, w), SurfaceFeature::kFace, -1};
}

namespace {

// Depth-first search of one subtree, nearer child first, pruned by the best distance so far.
// Holds the query state by value so the compiler keeps it in registers (no aliasing with the
// stack writes). Everything it prunes or tests without improving goes to the frontier `out`
// (see QueryScratch), with its lower bound as key = bound + travel.
struct Search {
  const Node* boxes;
  const SurfaceModel* model;
  QueryScratch::Entry* stack;
  QueryScratch::FrontierEntry* out;
  Vec3 p;
  double best;
  int best_triangle;
  TriangleClosestPoint best_hit;
  double travel = 0.0;
  int out_size = 0;
  bool recording = true;
  bool overflow = false;
  int nodes_visited = 0;
  int triangles_tested = 0;

  void record(int node, double bound_squared) noexcept {
    if (!recording) return;
    if (out_size == QueryScratch::kFrontierCapacity) {
      overflow = true;
      return;
    }
    out[out_size++] = {node, std::sqrt(bound_squared) + travel};
  }

  void subtree(int root, double root_bound) noexcept {
    if (root_bound >= best) {
      record(root, root_bound);
      return;
    }
    int top = 0;
    stack[0] = {root, root_bound};
    ++top;
    while (top > 0) {
      const QueryScratch::Entry entry = stack[--top];
      if (entry.bound_squared >= best) {
        record(entry.node, entry.bound_squared);
        continue;
      }
      const Node& node = boxes[entry.node];
      ++nodes_visited;
      if (isLeaf(node)) {
        const int t = leafTriangle(node);
        if (t == best_triangle) continue;
        const TriangleClosestPoint hit = closestPointOnTriangle(
            p, corner(*model, t, 0), corner(*model, t, 1), corner(*model, t, 2));
        ++triangles_tested;
        const double distance_squared = (p - hit.point).squaredNorm();
        if (distance_squared < best) {
          if (best_triangle >= 0) {
            record(model->triangle_leaf[static_cast<std::size_t>(best_triangle)], best);
          }
          best = distance_squared;
          best_triangle = t;
          best_hit = hit;
        } else {
          record(entry.node, distance_squared);
        }
        continue;
      }
      const int left = node.first_child;
      const int right = node.first_child + 1;
      const double left_bound = boundSquared(boxes[left], p);
      const double right_bound = boundSquared(boxes[right], p);
      // Push the farther child first so the nearer one is explored first. The stack never
      // holds more than depth + 1 entries (each pop pushes at most two; one per level waits).
      const bool left_first = left_bound <= right_bound;
      const int near_node = left_first ? left : right;
      const int far_node = left_first ? right : left;
      const double near_bound = left_first ? left_bound : right_bound;
      const double far_bound = left_first ? right_bound : left_bound;
      if (far_bound < best) {
        stack[top++] = {far_node, far_bound};
      } else {
        record(far_node, far_bound);
      }
      if (near_bound < best) {
        stack[top++] = {near_node, near_bound};
      } else {
        record(near_node, near_bound);
      }
    }
  }
};

// Fresh search into scratch.frontier: bottom-up from the warm-start leaf if there is one
// (every other triangle lies in exactly one sibling subtree of the leaf's ancestors, so
// searching those, innermost first, each pruned by its box, is exact and skips re-deriving the
// path the previous query already found), else from the root. Records the frontier only if
// `record` (callers that jump between distant points, e.g. samples over a probe face, would
// not reuse it).
void freshSearch(const SurfaceModel& model, QueryScratch& scratch, Search& search, bool record) {
  const Node* boxes = search.boxes;
  search.out = scratch.frontiers[static_cast<std::size_t>(scratch.frontier_current)].data();
  search.out_size = 0;
  search.overflow = false;
  search.recording = record;
  search.travel = 0.0;
  if (search.best_triangle >= 0) {
    int node = model.triangle_leaf[static_cast<std::size_t>(search.best_triangle)];
    while (node > 0) {
      const int parent = model.bvh_parent[static_cast<std::size_t>(node)];
      const int first = boxes[parent].first_child;
      const int sibling = node == first ? first + 1 : first;
      search.subtree(sibling, boundSquared(boxes[sibling], search.p));
      node = parent;
    }
  } else {
    search.subtree(0, boundSquared(boxes[0], search.p));
  }
  scratch.travel = 0.0;
  scratch.frontier_size = search.overflow || !record ? -1 : search.out_size;
  ++scratch.frontier_rebuilds;
}

// Incremental search from the previous query's frontier, p having moved by `step`: entries
// whose bound still exceeds the best distance stay; the others are searched again. Returns
// false (frontier unusable) if the new frontier overflowed.
bool frontierSearch(QueryScratch& scratch, Search& search, double step) {
  const double travel = scratch.travel + step;
  search.travel = travel;
  const int next = 1 - scratch.frontier_current;
  search.out = scratch.frontiers[static_cast<std::size_t>(next)].data();
  search.out_size = 0;
  search.overflow = false;
  // Slack for rounding in the bounds and the travel sum, far below the 1e-9 m contract.
  constexpr double kSlack = 1e-13;
  double best = search.best;
  double threshold = std::sqrt(best) + travel + kSlack;
  const int size = scratch.frontier_size;
  const QueryScratch::FrontierEntry* entries =
      scratch.frontiers[static_cast<std::size_t>(scratch.frontier_current)].data();
  for (int i = 0; i < size; ++i) {
    const QueryScratch::FrontierEntry entry = entries[i];
    if (entry.key >= threshold) {
      if (search.out_size == QueryScratch::kFrontierCapacity) return false;
      search.out[search.out_size++] = entry;
      continue;
    }
    search.subtree(entry.node, boundSquared(search.boxes[entry.node], search.p));
    if (search.overflow) return false;
    if (search.best != best) {
      best = search.best;
      threshold = std::sqrt(best) + travel + kSlack;
    }
  }
  scratch.frontier_current = next;
  scratch.frontier_size = search.out_size;
  scratch.travel = travel;
  return true;
}

}  // namespace

bool closestPoint(const SurfaceModel& model, QueryScratch& scratch, const Vec3& p,
                  SurfacePoint& out) noexcept {
  out.valid = false;
  scratch.nodes_visited = 0;
  scratch.triangles_tested = 0;
  if (!p.allFinite()) return false;
  const Node* boxes = &model.bvh->getBV(0);

  double best = std::numeric_limits<double>::infinity();
  int best_triangle = -1;
  TriangleClosestPoint best_hit{};
  const bool warm = scratch.model_id == model.id && scratch.last_triangle >= 0;
  if (warm) {
    best_triangle = scratch.last_triangle;
    best_hit =
        closestPointOnTriangle(p, corner(model, best_triangle, 0), corner(model, best_triangle, 1),
                               corner(model, best_triangle, 2));
    best = (p - best_hit.point).squaredNorm();
    ++scratch.triangles_tested;
  } else {
    scratch.frontier_size = -1;
  }

  Search search{boxes, &model, scratch.stack.data(), nullptr, p, best, best_triangle, best_hit};
  const double step = (p - scratch.last_point).norm();
  const double travel_budget = QueryScratch::kFrontierTravelEdges * model.mean_edge_length;
  const bool incremental = warm && scratch.frontier_size >= 0 &&
                           scratch.frontier_size <= QueryScratch::kFrontierRebuildSize &&
                           scratch.travel + step <= travel_budget;
  if (!incremental || !frontierSearch(scratch, search, step)) {
    // Restart from the warm-start triangle alone (the frontier search may have moved on).
    search = Search{boxes, &model, scratch.stack.data(), nullptr, p, best, best_triangle, best_hit};
    freshSearch(model, scratch, search, step <= travel_budget);
  }
  scratch.last_point = p;
  best_triangle = search.best_triangle;
  best_hit = search.best_hit;
  scratch.nodes_visited = search.nodes_visited;
  scratch.triangles_tested += search.triangles_tested;
  scratch.model_id = model.id;
  scratch.last_triangle = best_triangle;

  // Closest feature, sign, distance.
  const int t = best_triangle;
  const Eigen::Vector3i& tri = model.mesh.triangles[static_cast<std::size_t>(t)];
  const Vec3 diff = p - best_hit.point;
  const double distance = diff.norm();
  Vec3 pseudo_normal;
  switch (best_hit.feature) {
    case SurfaceFeature::kFace:
      pseudo_normal = model.face_normals[static_cast<std::size_t>(t)];
      break;
    case SurfaceFeature::kEdge:
      pseudo_normal = model.edge_normals[static_cast<std::size_t>(
          model.triangle_edges[static_cast<std::size_t>(t)][best_hit.feature_index])];
      break;
    case SurfaceFeature::kVertex:
    default:
      pseudo_normal = model.vertex_normals[static_cast<std::size_t>(tri[best_hit.feature_index])];
      break;
  }
  const double sign = pseudo_normal.dot(diff) >= 0.0 ? 1.0 : -1.0;
  out.triangle = t;
  out.barycentric = best_hit.barycentric;
  out.point = best_hit.point;
  out.feature = best_hit.feature;
  out.feature_index = best_hit.feature_index;
  if (best_hit.feature == SurfaceFeature::kFace) {
    out.signed_distance = pseudo_normal.dot(diff);  // = sign * distance, smooth across the face
    out.dd_dp = pseudo_normal;
  } else {
    out.signed_distance = sign * distance;
    out.dd_dp = distance > 1e-12 ? Vec3(sign * diff / distance) : pseudo_normal;
  }

  // Smooth normal, chart coordinates and chart direction: barycentric interpolation.
  const Eigen::Vector3d& lambda = best_hit.barycentric;
  Vec3 m = Vec3::Zero();
  Vec3 u = Vec3::Zero();
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k) {
    const std::size_t vk = static_cast<std::size_t>(tri[k]);
    m += lambda[k] * model.orientation_normals[vk];
    u += lambda[k] * model.chart.direction1[vk];
    s += lambda[k] * model.chart.s[vk];
  }
  // Their derivatives: exact inside a face. On an edge or a vertex the exact derivative keeps
  // only the part along the feature (none at a vertex), so J_rho would jump where the closest
  // point leaves a face; there the adjacent faces' derivatives are blended by the direction of
  // p instead, which equals each face's own derivative on the boundary of its face region.
  FieldDerivatives fields;
  const Vec3 outward = out.dd_dp;
  switch (best_hit.feature) {
    case SurfaceFeature::kFace:
      addFaceDerivatives(model, t, 1.0, fields);
      break;
    case SurfaceFeature::kEdge: {
      const int edge = model.triangle_edges[static_cast<std::size_t>(t)][best_hit.feature_index];
      const Eigen::Vector2i& sides = model.edge_triangles[static_cast<std::size_t>(edge)];
      const int other = sides[0] == t ? sides[1] : sides[0];
      if (other < 0) {
        addFaceDerivatives(model, t, 1.0, fields);
        break;
      }
      const double to_t = chordSquared(outward, model.face_normals[static_cast<std::size_t>(t)]);
      const double to_other =
          chordSquared(outward, model.face_normals[static_cast<std::size_t>(other)]);
      const double w = to_t + to_other > 1e-24 ? to_t / (to_t + to_other) : 0.5;
      addFaceDerivatives(model, t, 1.0 - w, fields);
      addFaceDerivatives(model, other, w, fields);
      break;
    }
    case SurfaceFeature::kVertex:
    default: {
      // Inverse squared-chord weights over the vertex's triangles: the nearest face normal
      // dominates as p approaches that face's region.
      const std::size_t v = static_cast<std::size_t>(tri[best_hit.feature_index]);
      const int begin = model.vertex_triangle_offsets[v];
      const int end = model.vertex_triangle_offsets[v + 1];
      double total = 0.0;
      for (int i = begin; i < end; ++i) {
        const int f = model.vertex_triangles[static_cast<std::size_t>(i)];
        total += 1.0 / (chordSquared(outward, model.face_normals[static_cast<std::size_t>(f)]) + 1e-8);
      }
      for (int i = begin; i < end; ++i) {
        const int f = model.vertex_triangles[static_cast<std::size_t>(i)];
        const double chord = chordSquared(outward, model.face_normals[static_cast<std::size_t>(f)]);
        addFaceDerivatives(model, f, 1.0 / (chord + 1e-8) / total, fields);
      }
      break;
    }
  }
  const Eigen::Matrix3d& dm = fields.dm;
  const Eigen::Matrix3d& du = fields.du;
  const Eigen::Matrix<double, 2, 3>& ds = fields.ds;
  const double m_norm = m.norm();
  const Vec3 normal = m / m_norm;
  const Eigen::Matrix3d normal_projector =
      Eigen::Matrix3d::Identity() - normal * normal.transpose();
  const Eigen::Matrix3d dnormal = normal_projector * dm / m_norm;
  out.normal = normal;
  out.dnormal_dp = dnormal;
  out.s = s;
  out.ds_dp = ds;

  // t1: the chart direction projected on the tangent plane, normalised.
  const double nu = normal.dot(u);
  const Vec3 w = u - normal * nu;
  const double w_norm = w.norm();
  Vec3 t1;
  if (w_norm > 1e-9) {
    // dw = du - dN (N.u) - N (u^T dN + N^T du)
    const Eigen::Matrix3d dw =
        du - dnormal * nu - normal * (u.transpose() * dnormal + normal.transpose() * du);
    t1 = w / w_norm;
    out.dtangent1_dp = (Eigen::Matrix3d::Identity() - t1 * t1.transpose()) * dw / w_norm;
  } else {
    t1 = normal.unitOrthogonal();  // chart direction along the normal: no tangent information
    out.dtangent1_dp.setZero();
  }
  out.frame.col(0) = t1;
  out.frame.col(1) = normal.cross(t1);
  out.frame.col(2) = normal;
  out.valid = true;
  return true;
}

}  // namespace ius::surface
