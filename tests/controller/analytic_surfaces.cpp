#include "controller/analytic_surfaces.hpp"

#include <Eigen/Geometry>

namespace ius::testing {

surface::SurfacePoint AnalyticPlane::query(const Eigen::Vector3d& p) const {
  surface::SurfacePoint out;
  const Eigen::Vector3d n = frame.col(2);
  const Eigen::Vector3d r = p - origin;
  out.valid = true;
  out.triangle = 0;
  out.signed_distance = n.dot(r);
  out.point = p - out.signed_distance * n;
  out.normal = n;
  out.frame = frame;
  out.s = Eigen::Vector2d(frame.col(0).dot(r), frame.col(1).dot(r));
  out.ds_dp.row(0) = frame.col(0).transpose();
  out.ds_dp.row(1) = frame.col(1).transpose();
  out.dd_dp = n;
  return out;
}

surface::SurfacePoint AnalyticSphere::query(const Eigen::Vector3d& p) const {
  surface::SurfacePoint out;
  const Eigen::Vector3d u = p - centre;
  const double length = u.norm();
  const Eigen::Vector3d n = u / length;
  const Eigen::Matrix3d dn_dp = (Eigen::Matrix3d::Identity() - n * n.transpose()) / length;
  out.valid = true;
  out.triangle = 0;
  out.signed_distance = length - radius;
  out.point = centre + radius * n;
  out.normal = n;
  out.dd_dp = n;
  out.dnormal_dp = dn_dp;
  out.s = radius * Eigen::Vector2d(n.x(), n.y());
  out.ds_dp = radius * dn_dp.topRows<2>();
  // t1 = a / |a| with a = e_x - n n_x.
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d a = ex - n * n.x();
  const double a_length = a.norm();
  const Eigen::Vector3d t1 = a / a_length;
  const Eigen::Matrix3d da_dn = -(n * ex.transpose() + n.x() * Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d dt1_da = (Eigen::Matrix3d::Identity() - t1 * t1.transpose()) / a_length;
  out.dtangent1_dp = dt1_da * da_dn * dn_dp;
  out.frame.col(0) = t1;
  out.frame.col(1) = n.cross(t1);
  out.frame.col(2) = n;
  return out;
}

}  // namespace ius::testing
