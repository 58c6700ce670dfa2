#include "control/controller/surface_coordinates.hpp"

#include <algorithm>
#include <cmath>

namespace ius::controller {
namespace {

Matrix3 skew(const Vector3& v) {
  Matrix3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace

Matrix3 desiredProbeRotation(const Matrix3& surface_frame, double psi) {
  const double c = std::cos(psi);
  const double s = std::sin(psi);
  // Rx(pi) * Rz(psi): flips the probe z-axis into the surface, then turns about the normal.
  Matrix3 flip_then_turn;
  flip_then_turn << c, -s, 0.0, -s, -c, 0.0, 0.0, 0.0, -1.0;
  return surface_frame * flip_then_turn;
}

bool computeSurfaceCoordinates(const model::Transform& tcp_pose,
                               const model::Jacobian& tcp_jacobian,
                               const surface::SurfacePoint& point, double psi,
                               SurfaceCoordinates& out, bool exact_jacobian) {
  if (!point.valid) return false;
  const Matrix3& frame = point.frame;
  const Matrix3 desired = desiredProbeRotation(frame, psi);

  // omega_d per unit dp_k = 1/2 sum_i f_i x df_i/dp_k over the columns of F; the constant
  // Rx(pi) Rz(psi) does not change the angular velocity.
  const Vector3 t1 = frame.col(0);
  const Vector3 t2 = frame.col(1);
  const Vector3 n = frame.col(2);
  Matrix3 rotation_rate;
  for (int k = 0; k < 3; ++k) {
    const Vector3 dt1 = point.dtangent1_dp.col(k);
    const Vector3 dn = point.dnormal_dp.col(k);
    const Vector3 dt2 = dn.cross(t1) + n.cross(dt1);
    rotation_rate.col(k) = 0.5 * (t1.cross(dt1) + t2.cross(dt2) + n.cross(dn));
  }

  Eigen::Quaterniond error(desired.transpose() * tcp_pose.rotation);
  error.normalize();
  if (error.w() < 0.0) error.coeffs() = -error.coeffs();

  const auto linear = tcp_jacobian.topRows<3>();
  const auto angular = tcp_jacobian.bottomRows<3>();
  // eps = vec(q_e), q_e of R_e = R_d^T R; d eps/dt = 1/2 (w I - [v]x) R_d^T (omega - omega_d).
  const Matrix3 eps_rate = 0.5 * (error.w() * Matrix3::Identity() - skew(error.vec()));

  Vector6 rho;
  rho.head<2>() = point.s;
  rho(2) = point.signed_distance;
  rho.tail<3>() = error.vec();
  TaskJacobian decoupled;
  decoupled.topRows<2>().noalias() = point.ds_dp * linear;
  decoupled.row(2).noalias() = point.dd_dp.transpose() * linear;
  const Matrix3 eps_rate_base = eps_rate * desired.transpose();
  decoupled.bottomRows<3>().noalias() = eps_rate_base * angular;
  TaskJacobian exact = TaskJacobian::Zero();
  if (exact_jacobian) {
    exact.topRows<3>() = decoupled.topRows<3>();
    exact.bottomRows<3>() = decoupled.bottomRows<3>();
    exact.bottomRows<3>().noalias() -= (eps_rate_base * rotation_rate) * linear;
  }

  if (!rho.allFinite() || !decoupled.allFinite() || !exact.allFinite()) return false;
  out.rho = rho;
  out.jacobian = exact;
  out.jacobian_decoupled = decoupled;
  out.desired_rotation = desired;
  out.desired_rotation_rate = rotation_rate;
  out.eps_rate = eps_rate_base;
  out.error = error;
  const double cos_axis = std::clamp(-n.dot(tcp_pose.rotation.col(2)), -1.0, 1.0);
  out.axis_misalignment_rad = std::acos(cos_axis);
  return true;
}

Vector6 surfaceRate(const SurfaceCoordinates& coordinates, const surface::SurfacePoint& point,
                    const Vector3& tcp_velocity, const Vector3& tcp_angular_velocity) {
  Vector6 rate;
  rate.head<2>().noalias() = point.ds_dp * tcp_velocity;
  rate(2) = point.dd_dp.dot(tcp_velocity);
  rate.tail<3>().noalias() =
      coordinates.eps_rate *
      (tcp_angular_velocity - coordinates.desired_rotation_rate * tcp_velocity);
  return rate;
}

}  // namespace ius::controller
