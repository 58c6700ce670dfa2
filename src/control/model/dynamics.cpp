// Dynamics in the base frame over the kinematics that forwardKinematics left in Data.
// Bodies are described by their world CoM and world rotational inertia about the CoM, which keeps
// every recursion to 3-vectors and 3x3 matrices.
#include <cmath>

#include "control/model/model.hpp"

namespace ius::model {

namespace {

inline std::size_t at(int i) {
  return static_cast<std::size_t>(i);
}

// Parallel-axis term: inertia of a point mass m at `offset` about the origin.
inline Matrix3 pointInertia(double mass, const Vector3& offset) {
  return mass * (offset.squaredNorm() * Matrix3::Identity() - offset * offset.transpose());
}

void worldMassProperties(const Model& model, Data& data) {
  for (int i = 0; i < kDof; ++i) {
    const Transform& pose = data.joint_pose[at(i)];
    const Inertia& inertia = model.joints[at(i)].inertia;
    data.com_world[at(i)] = pose * inertia.com;
    data.inertia_world[at(i)] =
        pose.rotation * inertia.rotational_about_com * pose.rotation.transpose();
  }
}

// Recursive Newton-Euler. `base_accel` is the linear acceleration of the base (-gravity to
// include gravity, zero for the velocity terms alone).
void rnea(const Model& model, Data& data, const JointVector& qdot, const JointVector& qddot,
          const Vector3& base_accel, JointVector& tau) {
  worldMassProperties(model, data);
  Vector3 omega = Vector3::Zero();
  Vector3 omega_dot = Vector3::Zero();
  Vector3 origin_accel = base_accel;  // linear acceleration of the previous joint's origin
  Vector3 previous_origin = Vector3::Zero();
  for (int i = 0; i < kDof; ++i) {
    const Vector3& axis = data.joint_axis[at(i)];
    const Vector3& origin = data.joint_pose[at(i)].translation;
    const Vector3 lever = origin - previous_origin;
    origin_accel += omega_dot.cross(lever) + omega.cross(omega.cross(lever));
    const Vector3 joint_rate = axis * qdot[i];
    omega_dot += axis * qddot[i] + omega.cross(joint_rate);
    omega += joint_rate;
    const Vector3 com_offset = data.com_world[at(i)] - origin;
    data.omega[at(i)] = omega;
    data.omega_dot[at(i)] = omega_dot;
    data.com_accel[at(i)] =
        origin_accel + omega_dot.cross(com_offset) + omega.cross(omega.cross(com_offset));
    previous_origin = origin;
  }
  Vector3 child_force = Vector3::Zero();
  Vector3 child_moment = Vector3::Zero();  // about the child's joint origin
  for (int i = kDof - 1; i >= 0; --i) {
    const Vector3& origin = data.joint_pose[at(i)].translation;
    const double mass = model.joints[at(i)].inertia.mass;
    const Matrix3& inertia = data.inertia_world[at(i)];
    const Vector3 body_force = mass * data.com_accel[at(i)];
    const Vector3& w = data.omega[at(i)];
    Vector3 moment = inertia * data.omega_dot[at(i)] + w.cross(inertia * w) +
                     (data.com_world[at(i)] - origin).cross(body_force) + child_moment;
    if (i + 1 < kDof) {
      moment += (data.joint_pose[at(i + 1)].translation - origin).cross(child_force);
    }
    const Vector3 force = body_force + child_force;
    data.force[at(i)] = force;
    data.moment[at(i)] = moment;
    tau[i] = data.joint_axis[at(i)].dot(moment);
    child_force = force;
    child_moment = moment;
  }
}

}  // namespace

const JointVector& computeGravity(const Model& model, Data& data) {
  // g_i = -a_i . ((h_i - m_i p_i) x gravity), with m_i and h_i the mass and first moment of
  // everything outboard of joint i: one backward pass.
  double outboard_mass = 0.0;
  Vector3 outboard_moment = Vector3::Zero();
  for (int i = kDof - 1; i >= 0; --i) {
    const Inertia& inertia = model.joints[at(i)].inertia;
    const Transform& pose = data.joint_pose[at(i)];
    outboard_mass += inertia.mass;
    outboard_moment += inertia.mass * (pose * inertia.com);
    const Vector3 lever = outboard_moment - outboard_mass * pose.translation;
    data.gravity_torque[i] = -data.joint_axis[at(i)].dot(lever.cross(model.gravity));
  }
  return data.gravity_torque;
}

const JointMatrix& computeMassMatrix(const Model& model, Data& data) {
  worldMassProperties(model, data);
  // Composite rigid bodies, outboard to inboard: mass, CoM and rotational inertia about the CoM.
  double composite_mass = 0.0;
  Vector3 composite_com = Vector3::Zero();
  Matrix3 composite_inertia = Matrix3::Zero();
  for (int i = kDof - 1; i >= 0; --i) {
    const double mass = model.joints[at(i)].inertia.mass;
    const Vector3& com = data.com_world[at(i)];
    const double total = composite_mass + mass;
    const Vector3 combined_com = (composite_mass * composite_com + mass * com) / total;
    composite_inertia = composite_inertia +
                        pointInertia(composite_mass, composite_com - combined_com) +
                        data.inertia_world[at(i)] + pointInertia(mass, com - combined_com);
    composite_mass = total;
    composite_com = combined_com;

    // Unit acceleration of joint i moves the composite body i..n-1: the wrench it needs, about
    // the composite CoM, projected on every joint axis j <= i.
    const Vector3& axis = data.joint_axis[at(i)];
    const Vector3 force =
        composite_mass * axis.cross(composite_com - data.joint_pose[at(i)].translation);
    const Vector3 moment_about_com = composite_inertia * axis;
    for (int j = 0; j <= i; ++j) {
      const Vector3 moment =
          moment_about_com + (composite_com - data.joint_pose[at(j)].translation).cross(force);
      data.mass(j, i) = data.joint_axis[at(j)].dot(moment);
      data.mass(i, j) = data.mass(j, i);
    }
  }
  return data.mass;
}

bool factorizeMassMatrix(Data& data) {
  // Right-looking L D L^T at the fixed size (Eigen's LLT runs its dynamic-size kernel here), then
  // L D^1/2: the chain from one pivot to the next is one division, and the square roots run side
  // by side at the end. Whole columns are updated (fixed length, vectorised); what lands above
  // the diagonal is never read. A pivot that is not positive (or NaN) fails.
  JointMatrix& a = data.mass_factor;
  JointVector& inverse_root = data.mass_factor_diagonal_inverse;
  a = data.mass;
  JointVector pivot;
  for (int j = 0; j < kDof; ++j) {
    pivot(j) = a(j, j);
    if (!(pivot(j) > 0.0) || !std::isfinite(pivot(j))) return false;
    const double inverse = 1.0 / pivot(j);
    for (int k = j + 1; k < kDof; ++k) a.col(k) -= (a(k, j) * inverse) * a.col(j);
    a.col(j) *= inverse;  // column j of the unit lower factor
  }
  for (int j = 0; j < kDof; ++j) {
    const double root = std::sqrt(pivot(j));
    a.col(j) *= root;
    a(j, j) = root;
    inverse_root(j) = 1.0 / root;
  }
  return true;
}

const JointVector& computeCoriolis(const Model& model, Data& data, const JointVector& qdot) {
  rnea(model, data, qdot, JointVector::Zero(), Vector3::Zero(), data.coriolis_torque);
  return data.coriolis_torque;
}

JointVector inverseDynamics(const Model& model, Data& data, const JointVector& qdot,
                            const JointVector& qddot) {
  JointVector tau;
  rnea(model, data, qdot, qddot, -model.gravity, tau);
  return tau;
}

}  // namespace ius::model
