#include "sim/bus_sim/phantom_scene.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "control/surface/closest_point.hpp"
#include "geometry/brain_dome.hpp"

namespace ius::sim {

Eigen::Isometry3d defaultBaseTPhantom() {
  return Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, 0.0));
}

PhantomScene makeDomeScene(const Eigen::Isometry3d& base_T_phantom, int rings) {
  geometry::BrainDomeParams params;
  params.rings = rings;
  const geometry::BrainDome dome(params);
  PhantomScene scene;
  scene.mesh = dome.mesh();
  for (auto& v : scene.mesh.vertices) v = base_T_phantom * v;
  const Eigen::Vector3d crown = dome.levelCrown();
  scene.crown = base_T_phantom * crown;
  return scene;
}

model::JointVector postureWithTcpAt(const model::Model& robot, const Eigen::Vector3d& target,
                                    const Eigen::Vector3d& axis, const model::JointVector& seed) {
  const model::FrameIndex tcp = model::frameIndex(robot, "probe_tcp");
  if (tcp < 0) throw std::runtime_error("postureWithTcpAt: the model has no probe_tcp frame");
  model::Data data;
  model::forwardKinematics(robot, data, seed);
  const Eigen::Matrix3d seed_rotation = model::framePose(robot, data, tcp).rotation;
  const Eigen::Matrix3d rotation =
      Eigen::Quaterniond::FromTwoVectors(seed_rotation.col(2), axis.normalized())
          .toRotationMatrix() *
      seed_rotation;
  model::JointVector q = seed;
  model::Jacobian jacobian;
  for (int iteration = 0; iteration < 200; ++iteration) {
    model::forwardKinematics(robot, data, q);
    const model::Transform pose = model::framePose(robot, data, tcp);
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = target - pose.translation;
    const Eigen::AngleAxisd rot(rotation * pose.rotation.transpose());
    error.tail<3>() = rot.angle() * rot.axis();
    if (error.head<3>().norm() < 1e-4 && error.tail<3>().norm() < 1e-3) return q;
    model::frameJacobian(robot, data, tcp, jacobian);
    const Eigen::Matrix<double, 6, 6> jjt =
        jacobian * jacobian.transpose() + 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
    model::JointVector dq = jacobian.transpose() * jjt.ldlt().solve(error);
    // Null-space pull towards the seed keeps the elbow where the board's posture has it.
    q += dq + 0.05 * (seed - q) -
         0.05 * jacobian.transpose() * jjt.ldlt().solve(jacobian * (seed - q));
  }
  throw std::runtime_error("postureWithTcpAt: IK did not converge for the probe above the phantom");
}

}  // namespace ius::sim

namespace ius::sim {

model::JointVector postureAboveSurface(const model::Model& robot, const surface::SurfaceModel& s,
                                       const Eigen::Vector3d& near, double height,
                                       const model::JointVector& seed) {
  surface::QueryScratch scratch;
  surface::SurfacePoint point;
  if (!surface::closestPoint(s, scratch, near, point) || !point.valid) {
    throw std::runtime_error("postureAboveSurface: no surface point near the target");
  }
  return postureWithTcpAt(robot, point.point + height * point.normal, -point.normal, seed);
}

}  // namespace ius::sim
