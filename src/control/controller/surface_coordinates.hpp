#pragma once
// rho(q) = (s1, s2, d, eps) and its Jacobian J_rho, from the probe TCP pose, its geometric
// Jacobian and the surface query result at the TCP position. The controller does not care how
// the SurfacePoint was produced (mesh query or analytic surface).
#include <Eigen/Geometry>

#include "control/controller/controller_types.hpp"
#include "control/surface/surface_point.hpp"

namespace ius::controller {

struct SurfaceCoordinates {
  Vector6 rho = Vector6::Zero();
  TaskJacobian jacobian = TaskJacobian::Zero();  // exact: rhodot = J qdot
  // J with R_d held fixed in the eps rows (they map the probe's own angular velocity only): the
  // surface's turning under a moving probe is left to the rate term instead of the stiffness.
  TaskJacobian jacobian_decoupled = TaskJacobian::Zero();
  // Desired probe rotation R_d in the base frame: the probe z-axis along -n, its x-axis along
  // t1 rotated by the commanded angle psi about the normal.
  Matrix3 desired_rotation = Matrix3::Identity();
  // Angular velocity of R_d per unit TCP velocity (omega_d = W_d pdot), from the derivatives of
  // the smooth normal and tangent; it is what keeps J_rho exact on curved surfaces.
  Matrix3 desired_rotation_rate = Matrix3::Zero();
  // d eps / d omega for an angular velocity omega in the base frame: eps_dot = E (omega - omega_d).
  Matrix3 eps_rate = Matrix3::Zero();
  // Error rotation R_d^T R as a unit quaternion with w >= 0; eps is its vector part.
  Eigen::Quaterniond error = Eigen::Quaterniond::Identity();
  // Angle between the probe z-axis and -n (rad), for monitoring.
  double axis_misalignment_rad = 0.0;
};

// R_d = F * Rx(pi) * Rz(psi), with F = point.frame = (t1, t2, n).
Matrix3 desiredProbeRotation(const Matrix3& surface_frame, double psi);

// Fills rho, J_rho and the quantities above. Needs point.valid; returns false (and leaves `out`
// unchanged) when the point is invalid or a value is not finite. Without exact_jacobian the
// exact J_rho is not formed (out.jacobian is zero): a controller on the decoupled rows gets
// rhodot from surfaceRate instead.
bool computeSurfaceCoordinates(const model::Transform& tcp_pose,
                               const model::Jacobian& tcp_jacobian,
                               const surface::SurfacePoint& point, double psi,
                               SurfaceCoordinates& out, bool exact_jacobian = true);

// The exact rhodot = J_rho qdot from the TCP's linear and angular velocity, without J_rho:
// (ds/dp v, dd/dp . v, E (omega - W_d v)).
Vector6 surfaceRate(const SurfaceCoordinates& coordinates, const surface::SurfacePoint& point,
                    const Vector3& tcp_velocity, const Vector3& tcp_angular_velocity);

}  // namespace ius::controller
