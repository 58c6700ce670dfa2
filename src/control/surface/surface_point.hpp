#pragma once
// What the RT surface query returns for one query point p (the probe TCP), all in the base frame.
// Produced by control/surface, consumed by the controller (rho, J_rho) and the safety monitor.
#include <Eigen/Core>
#include <cstdint>

namespace ius::surface {

// Which part of the closest triangle holds the closest point (it selects the pseudo-normal).
enum class SurfaceFeature : std::uint8_t { kFace, kEdge, kVertex };

struct SurfacePoint {
  bool valid = false;
  int triangle = -1;                                      // index of the closest triangle
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // of the closest point in it
  Eigen::Vector3d point = Eigen::Vector3d::Zero();        // closest point on the mesh
  // Distance from the surface, positive on the outside. The sign comes from the angle-weighted
  // pseudo-normal of the closest feature (face, edge or vertex), so it is exact for closed and
  // open meshes alike.
  double signed_distance = 0.0;
  // Smooth unit normal: the model's orientation normals (the vertex normals, optionally smoothed
  // over the probe footprint) interpolated with the barycentrics, so it is continuous when the
  // closest point crosses an edge. It sets the desired probe orientation.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  // Tangent frame, columns (t1, t2, normal), right-handed; t1 is the interpolated chart
  // direction of s1 projected on the tangent plane. Continuous like the normal.
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  Eigen::Vector2d s = Eigen::Vector2d::Zero();  // chart coordinates (m)
  // Derivatives with respect to the query point p, for J_rho. dd_dp is exact. The others are
  // exact while the closest point is inside a face; on an edge or a vertex they are blended from
  // the adjacent faces' derivatives (by the direction of p), since the exact ones lose their
  // across-feature part there and J_rho would jump when the probe crosses an edge:
  Eigen::Matrix<double, 2, 3> ds_dp = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Vector3d dd_dp = Eigen::Vector3d::Zero();         // gradient of signed_distance
  Eigen::Matrix3d dnormal_dp = Eigen::Matrix3d::Zero();    // d normal / d p
  Eigen::Matrix3d dtangent1_dp = Eigen::Matrix3d::Zero();  // d t1 / d p
  // Added by control/surface (additive): the closest feature of `triangle`; feature_index is
  // the local edge k = (v_k, v_k+1) or the local vertex k, and -1 for the face.
  SurfaceFeature feature = SurfaceFeature::kFace;
  int feature_index = -1;
};

}  // namespace ius::surface
