#include "bench/peers/fcl_point_query.hpp"

#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

namespace ius::bench::peers {

FclPointQuery::FclPointQuery(std::shared_ptr<const fcl::BVHModel<fcl::OBBRSSd>> bvh)
    : bvh_(std::move(bvh)) {}

PeerAnswer FclPointQuery::closest(const Eigen::Vector3d& p, int /*warm_triangle*/) {
  static const fcl::Sphered point_sized_sphere(kSphereRadius);
  fcl::Transform3d at = fcl::Transform3d::Identity();
  at.translation() = p;
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.enable_signed_distance = true;
  fcl::DistanceResultd result;
  fcl::distance(bvh_.get(), fcl::Transform3d::Identity(), &point_sized_sphere, at, request, result);
  PeerAnswer answer;
  answer.point = result.nearest_points[0];
  answer.triangle = result.b1;
  return answer;
}

}  // namespace ius::bench::peers
