#pragma once
// Soft-tissue contact of the probe face: a Winkler foundation (independent springs) over a grid
// of samples on the face, pressed against the undeformed tissue surface. Per sample i with depth
// delta_i = -signed_distance > 0:
//   normal force  f_n = max(0, k_w A_i delta_i + c_w A_i delta_i_dot)   (no adhesion)
//   friction      f_t = -mu f_n v_t / sqrt(|v_t|^2 + v_s^2)            (regularised Coulomb)
// with A_i the sample's share of the face area and v_t its velocity in the tangent plane.
// Full-face stiffness is k_w * face area (6.25e5 N/m^3 * 12 x 40 mm = 300 N/m, the order of
// 10 wt% gelatine under a linear probe).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "board/board.hpp"
#include "sim/plant/tissue_surface.hpp"

namespace ius::sim {

// The wrench the tissue exerts on the probe, in the world frame; the moment is about the face
// centre (the probe TCP origin).
struct ContactWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  int samples_in_contact = 0;
  double max_depth_m = 0.0;
};

class WinklerContact {
 public:
  // Validates the configuration (throws std::invalid_argument naming the field and the value).
  explicit WinklerContact(const board::TissueContact& config);

  // face_rotation / face_origin: the probe TCP frame in the world (face in its x-y plane);
  // linear_velocity of the TCP origin and angular_velocity of the probe, both in the world.
  // Queries sample i as surface.sampleSignedDistance(i, ...). Does not allocate (a surface
  // may, on a sample's first query: MeshTissue).
  ContactWrench compute(TissueSurface& surface, const Eigen::Matrix3d& face_rotation,
                        const Eigen::Vector3d& face_origin, const Eigen::Vector3d& linear_velocity,
                        const Eigen::Vector3d& angular_velocity) const;

  double fullFaceStiffness() const;  // N/m
  double sampleArea() const { return sample_area_; }
  int sampleCount() const { return static_cast<int>(samples_.size()); }
  const board::TissueContact& config() const { return config_; }

 private:
  board::TissueContact config_;
  std::vector<Eigen::Vector3d> samples_;  // cell centres in the face frame (z = 0)
  double sample_area_ = 0.0;
};

}  // namespace ius::sim
