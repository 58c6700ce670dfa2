#pragma once
// The closest-point peers the surface-query bench times against ours (issue 15): each answers
// "closest point of p on the mesh" exactly, in double precision, and may be warm-started from the
// triangle its previous answer lay on. Only the closest point and its triangle are computed (ours
// also fills the chart coordinates, the normal and their derivatives: the peers do less work).
#include <Eigen/Core>
#include <string>

namespace ius::bench::peers {

struct PeerAnswer {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int triangle = -1;
};

class ClosestPointPeer {
 public:
  virtual ~ClosestPointPeer() = default;
  virtual const char* name() const = 0;  // the bench prefix: embree, cgal, fcl
  // warm_triangle >= 0: a triangle near the answer (the previous one); the search then starts
  // with that triangle's distance as its bound. -1: cold.
  virtual PeerAnswer closest(const Eigen::Vector3d& p, int warm_triangle) = 0;
  virtual bool warmStartSupported() const = 0;
  // Points nearer the mesh than this get no exact answer (FCL's sphere then collides).
  virtual double exactBeyondDistance() const { return 0.0; }
};

}  // namespace ius::bench::peers
