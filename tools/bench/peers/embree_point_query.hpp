#pragma once
// Peer: Embree 3's BVH with rtcPointQuery and an exact double-precision closest-point callback
// (the float tutorial callback errs by up to 6e-9 m). Embree's boxes hold float vertices and it
// sees p in float, so the radius it prunes with is the exact distance plus 1e-6 relative and
// 1e-7 m (far above a float ulp at 0.1 m, 7e-9 m): the answer stays exact. One build thread
// ("threads=1"), as the RT ingest would use.
#include <embree3/rtcore.h>

#include <vector>

#include "bench/peers/closest_point_peer.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ius::bench::peers {

class EmbreePointQuery final : public ClosestPointPeer {
 public:
  explicit EmbreePointQuery(const geometry::TriangleMesh& mesh);
  ~EmbreePointQuery() override;
  EmbreePointQuery(const EmbreePointQuery&) = delete;
  EmbreePointQuery& operator=(const EmbreePointQuery&) = delete;

  const char* name() const override { return "embree"; }
  bool warmStartSupported() const override { return true; }
  PeerAnswer closest(const Eigen::Vector3d& p, int warm_triangle) override;

 private:
  const geometry::TriangleMesh& mesh_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace ius::bench::peers
