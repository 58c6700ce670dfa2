#include <cmath>
#include <cstring>

#include "control/model/model.hpp"

namespace ius::model {

FrameIndex frameIndex(const Model& model, const std::string& name) {
  for (int i = 0; i < model.frame_count; ++i) {
    if (std::strncmp(model.frames[static_cast<std::size_t>(i)].name.data(), name.c_str(),
                     model.frames[0].name.size()) == 0) {
      return static_cast<FrameIndex>(i);
    }
  }
  return -1;
}

namespace {

// origin_rotation * Rot(axis, angle). Joints about +z (every DH-style URDF) take the fast path:
// a plane rotation of two columns instead of a 3x3 product.
inline Matrix3 rotateAboutAxis(const Matrix3& origin_rotation, const Vector3& axis, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  if (axis.z() == 1.0) {
    Matrix3 out;
    out.col(0) = c * origin_rotation.col(0) + s * origin_rotation.col(1);
    out.col(1) = c * origin_rotation.col(1) - s * origin_rotation.col(0);
    out.col(2) = origin_rotation.col(2);
    return out;
  }
  Matrix3 skew;
  skew << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  const Matrix3 rotation = Matrix3::Identity() + s * skew + (1.0 - c) * skew * skew;
  return origin_rotation * rotation;
}

}  // namespace

void forwardKinematics(const Model& model, Data& data, const JointVector& q) {
  data.q = q;
  Transform parent;
  for (int i = 0; i < kDof; ++i) {
    const Joint& joint = model.joints[static_cast<std::size_t>(i)];
    Transform& pose = data.joint_pose[static_cast<std::size_t>(i)];
    pose.translation = parent.rotation * joint.origin.translation + parent.translation;
    pose.rotation = rotateAboutAxis(parent.rotation * joint.origin.rotation, joint.axis, q[i]);
    data.joint_axis[static_cast<std::size_t>(i)] = pose.rotation * joint.axis;
    parent = pose;
  }
}

Transform framePose(const Model& model, const Data& data, FrameIndex frame) {
  const Frame& f = model.frames[static_cast<std::size_t>(frame)];
  if (f.joint < 0) return f.placement;
  return data.joint_pose[static_cast<std::size_t>(f.joint)] * f.placement;
}

void frameJacobian(const Model& model, const Data& data, FrameIndex frame, Jacobian& jacobian) {
  const Frame& f = model.frames[static_cast<std::size_t>(frame)];
  jacobian.setZero();
  if (f.joint < 0) return;
  const Vector3 origin =
      data.joint_pose[static_cast<std::size_t>(f.joint)] * f.placement.translation;
  for (int i = 0; i <= f.joint; ++i) {
    const Vector3& axis = data.joint_axis[static_cast<std::size_t>(i)];
    jacobian.block<3, 1>(0, i) =
        axis.cross(origin - data.joint_pose[static_cast<std::size_t>(i)].translation);
    jacobian.block<3, 1>(3, i) = axis;
  }
}

}  // namespace ius::model
