#pragma once
// RT closest-point query of the probe TCP on a SurfaceModel: traverses the model's FCL
// BVHModel<OBBRSS> tree (FCL's nodes, children and OBBs, read in place)
// with a fixed-size stack, nearer child first, pruning with the exact point-to-OBB distance
// (a true lower bound, so the result is exact), and starts from the last query's triangle as the
// initial upper bound (warm start). Exact point-triangle closest point (Ericson, Real-Time
// Collision Detection 5.1.5) with face/edge/vertex detection; the sign of d comes from that
// feature's angle-weighted pseudo-normal. Fills SurfacePoint (surface_point.hpp) including the
// exact derivatives with respect to p. No allocation, no exceptions, no locks.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "control/surface/surface_model.hpp"
#include "control/surface/surface_point.hpp"

namespace ius::surface {

// Per-caller mutable state of the query (one per RT thread / per probe). Preallocated, fixed
// size: the traversal stack holds at most depth + 1 entries, and buildSurfaceModel() rejects
// trees deeper than kStackCapacity - 2.
//
// Temporal coherence (the RT loop moves p by micrometres per cycle): besides the last triangle,
// the scratch keeps the search's frontier, the pruned subtrees and tested leaves that together
// with the best triangle cover the whole mesh, each with the lower bound of its distance that
// pruned it. The distance to a box or a triangle is 1-Lipschitz in p, so after p has travelled
// a path length L a bound b is still a bound b - L: the next query re-examines only the entries
// whose bound fell below its current best distance, which keeps the result exact. The frontier
// is rebuilt by a fresh search when it grows, overflows or p has travelled farther than
// kFrontierTravelEdges mean edge lengths since it was built; after a jump that long no frontier
// is recorded (a caller alternating between distant points would never reuse it).
struct QueryScratch {
  static constexpr int kStackCapacity = 128;
  static constexpr int kFrontierCapacity = 256;
  static constexpr int kFrontierRebuildSize = 160;
  static constexpr double kFrontierTravelEdges = 2.0;
  struct Entry {
    int node;
    double bound_squared;
  };
  // A subtree (internal node or leaf) outside the search: no triangle in it is closer to p than
  // key - travel.
  struct FrontierEntry {
    int node;
    double key;
  };
  std::array<Entry, kStackCapacity> stack{};
  // Double buffer: the query reads frontiers[current] and writes the other one.
  std::array<std::array<FrontierEntry, kFrontierCapacity>, 2> frontiers{};
  int frontier_current = 0;
  int frontier_size = -1;  // of frontiers[frontier_current]; -1: no valid frontier
  double travel = 0.0;     // path length of p since the frontier was built
  Eigen::Vector3d last_point = Eigen::Vector3d::Zero();
  int last_triangle = -1;      // warm start, valid for model_id only
  std::uint64_t model_id = 0;  // the model last_triangle belongs to
  int nodes_visited = 0;       // statistics of the last query
  int triangles_tested = 0;
  int frontier_rebuilds = 0;  // statistics: fresh searches so far
};

// Closest point of p on the model's mesh. Returns false (out.valid = false) only if p is not
// finite. noexcept, allocation-free.
bool closestPoint(const SurfaceModel& model, QueryScratch& scratch, const Eigen::Vector3d& p,
                  SurfacePoint& out) noexcept;

// Exact closest point of p on triangle (a, b, c) with its barycentrics and feature; shared with
// tests and tools. feature_index as in SurfacePoint.
struct TriangleClosestPoint {
  Eigen::Vector3d point;
  Eigen::Vector3d barycentric;
  SurfaceFeature feature;
  int feature_index;
};
TriangleClosestPoint closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b,
                                            const Eigen::Vector3d& c) noexcept;

}  // namespace ius::surface
