#pragma once
// The undeformed tissue surface as the contact model sees it: the signed distance of a point
// (positive outside the tissue) and the outward unit normal of the closest surface point.
// Implemented analytically (analytic_tissue.hpp) and over a mesh (mesh_tissue.hpp).
#include <Eigen/Core>

namespace ius::sim {

class TissueSurface {
 public:
  virtual ~TissueSurface() = default;
  // False when the surface cannot answer for p (then p is treated as outside). Non-const: mesh
  // queries keep a warm-start scratch.
  virtual bool signedDistance(const Eigen::Vector3d& p, double& distance,
                              Eigen::Vector3d& normal) = 0;
  // The same answer for the point `sample` (0, 1, ...) of a caller that queries a fixed set of
  // points in turn, each moving a little from one call to the next (the probe face's contact
  // samples, every plant step): a surface may keep a warm start per sample. The default is
  // signedDistance().
  virtual bool sampleSignedDistance(int sample, const Eigen::Vector3d& p, double& distance,
                                    Eigen::Vector3d& normal) {
    (void)sample;
    return signedDistance(p, distance, normal);
  }
};

}  // namespace ius::sim
