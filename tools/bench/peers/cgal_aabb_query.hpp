#pragma once
// Peer: CGAL 5.5's AABB tree over the mesh's triangles (Simple_cartesian<double>, exact enough
// for double input), with its distance-acceleration KD-tree, queried with
// closest_point_and_primitive; warm-started with the previous answer as the hint.
#include <memory>

#include "bench/peers/closest_point_peer.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ius::bench::peers {

class CgalAabbQuery final : public ClosestPointPeer {
 public:
  explicit CgalAabbQuery(const geometry::TriangleMesh& mesh);
  ~CgalAabbQuery() override;
  const char* name() const override { return "cgal"; }
  bool warmStartSupported() const override { return true; }
  PeerAnswer closest(const Eigen::Vector3d& p, int warm_triangle) override;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace ius::bench::peers
