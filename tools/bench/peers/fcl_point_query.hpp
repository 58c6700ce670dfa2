#pragma once
// Peer: fcl::distance between the model's own BVHModel<OBBRSS> (the tree our query reads) and a
// point-sized sphere (radius 1e-4 m: FCL bounds a sphere by a box around its circumscribing
// icosahedron, so a larger sphere loosens the pruning) with nearest points requested. The
// closest point is the mesh-side nearest point. FCL takes no warm start.
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include <memory>

#include "bench/peers/closest_point_peer.hpp"

namespace ius::bench::peers {

class FclPointQuery final : public ClosestPointPeer {
 public:
  explicit FclPointQuery(std::shared_ptr<const fcl::BVHModel<fcl::OBBRSSd>> bvh);
  const char* name() const override { return "fcl"; }
  bool warmStartSupported() const override { return false; }
  PeerAnswer closest(const Eigen::Vector3d& p, int warm_triangle) override;
  // Within the sphere's radius of the mesh FCL reports a collision, not the closest point.
  double exactBeyondDistance() const override { return kSphereRadius; }
  static constexpr double kSphereRadius = 1e-4;

 private:
  std::shared_ptr<const fcl::BVHModel<fcl::OBBRSSd>> bvh_;
};

}  // namespace ius::bench::peers
