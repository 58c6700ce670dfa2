#pragma once
// The robot model used by the RT loop: a serial 7-DoF chain with fixed-size Eigen types.
// Built once from the URDF at start-up (model_builder.hpp); after that, free functions on
// (const Model&, Data&) compute kinematics and dynamics without allocating (Pinocchio pattern).
#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ius::model {

inline constexpr int kDof = 7;
inline constexpr int kMaxFrames = 24;

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using JointVector = Eigen::Matrix<double, kDof, 1>;
using JointMatrix = Eigen::Matrix<double, kDof, kDof>;
// Geometric Jacobian: rows 0-2 linear velocity of the frame origin, rows 3-5 angular velocity,
// both in the base frame (the same convention as KDL's ChainJntToJacSolver).
using Jacobian = Eigen::Matrix<double, 6, kDof>;

// A rigid transform x -> rotation * x + translation.
struct Transform {
  Matrix3 rotation = Matrix3::Identity();
  Vector3 translation = Vector3::Zero();

  Transform operator*(const Transform& rhs) const {
    return {rotation * rhs.rotation, rotation * rhs.translation + translation};
  }
  Vector3 operator*(const Vector3& point) const { return rotation * point + translation; }
  Transform inverse() const {
    Transform inv;
    inv.rotation = rotation.transpose();
    inv.translation = -(inv.rotation * translation);
    return inv;
  }
};

// Mass properties of one body, expressed in the body's own (joint) frame.
struct Inertia {
  double mass = 0.0;
  Vector3 com = Vector3::Zero();
  Matrix3 rotational_about_com = Matrix3::Zero();
};

// Joint i: its frame sits at `origin` in the frame of joint i-1 (the base for i = 0) and rotates
// about `axis` (unit, in its own frame). The body after joint i carries `inertia`, which includes
// every fixed link and payload rigidly attached to it.
struct Joint {
  Transform origin;
  Vector3 axis = Vector3::UnitZ();
  Inertia inertia;
  // origin.rotation as a signed permutation, when it is one (URDF rpy in multiples of pi/2, as
  // on most arms): column k of R * origin.rotation is then column_sign[k] * R.col(column_source[k])
  // and forward kinematics selects columns instead of multiplying matrices.
  bool origin_is_signed_permutation = false;
  std::array<int, 3> column_source{0, 1, 2};
  std::array<double, 3> column_sign{1.0, 1.0, 1.0};
};

// Sets joint.origin_is_signed_permutation and its columns from joint.origin.rotation; snaps the
// rotation's entries within 1e-12 of 0 or +-1 to them when it is one (cos(pi/2) is 6e-17).
void classifyOrigin(Joint& joint);

using FrameIndex = std::int16_t;

// A named frame rigidly attached to a joint's body (joint = -1 is the base).
struct Frame {
  std::array<char, 32> name{};
  int joint = -1;
  Transform placement;  // in the joint's frame
};

struct JointLimits {
  JointVector position_min = JointVector::Zero();
  JointVector position_max = JointVector::Zero();
  JointVector velocity_max = JointVector::Zero();
  JointVector effort_max = JointVector::Zero();
};

struct Model {
  std::array<Joint, kDof> joints;
  std::array<std::array<char, 32>, kDof> joint_names{};
  std::array<Frame, kMaxFrames> frames;
  int frame_count = 0;
  JointLimits limits;
  Vector3 gravity = Vector3(0.0, 0.0, -9.81);  // in the base frame
};

// Everything the functions write; preallocated, reused every cycle.
struct Data {
  std::array<Transform, kDof> joint_pose;  // base -> joint i frame, after forwardKinematics
  std::array<Vector3, kDof> joint_axis;    // axis of joint i in the base frame
  JointVector q = JointVector::Zero();     // the configuration forwardKinematics used
  JointVector gravity_torque = JointVector::Zero();
  JointVector coriolis_torque = JointVector::Zero();
  JointMatrix mass = JointMatrix::Zero();
  // M = L L^T after factorizeMassMatrix: L in the lower triangle (the upper one is scratch).
  JointMatrix mass_factor = JointMatrix::Zero();
  JointVector mass_factor_diagonal_inverse = JointVector::Zero();  // 1 / L_ii, for the solves
  // Scratch for the recursive algorithms, in the base frame.
  std::array<Vector3, kDof> com_world;
  std::array<Matrix3, kDof> inertia_world;  // rotational inertia about the CoM
  std::array<Vector3, kDof> omega;
  std::array<Vector3, kDof> omega_dot;
  std::array<Vector3, kDof> com_accel;
  std::array<Vector3, kDof> force;
  std::array<Vector3, kDof> moment;
};

// Looks a frame up by name (start-up only; returns -1 when absent). Joint frames are named after
// the URDF child link of each joint; tool frames after the board.
FrameIndex frameIndex(const Model& model, const std::string& name);

// Fills data.joint_pose and data.joint_axis for q. Every function below reads them.
void forwardKinematics(const Model& model, Data& data, const JointVector& q);

// Pose of a frame in the base frame (after forwardKinematics).
Transform framePose(const Model& model, const Data& data, FrameIndex frame);

// Geometric Jacobian of a frame's origin (after forwardKinematics).
void frameJacobian(const Model& model, const Data& data, FrameIndex frame, Jacobian& jacobian);

// g(q): the torque that holds the arm against gravity (after forwardKinematics).
const JointVector& computeGravity(const Model& model, Data& data);

// M(q) by the composite rigid body algorithm (after forwardKinematics).
const JointMatrix& computeMassMatrix(const Model& model, Data& data);

// Cholesky factorisation of data.mass (after computeMassMatrix); false if not positive definite.
bool factorizeMassMatrix(Data& data);

// C(q, qdot) qdot by recursive Newton-Euler with zero gravity and acceleration
// (after forwardKinematics).
const JointVector& computeCoriolis(const Model& model, Data& data, const JointVector& qdot);

// Full inverse dynamics M qddot + C qdot + g by recursive Newton-Euler (after forwardKinematics).
JointVector inverseDynamics(const Model& model, Data& data, const JointVector& qdot,
                            const JointVector& qddot);

}  // namespace ius::model
