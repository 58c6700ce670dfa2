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

void classifyOrigin(Joint& joint) {
  constexpr double kTolerance = 1e-12;
  Matrix3 snapped = Matrix3::Zero();
  std::array<int, 3> source{};
  std::array<double, 3> sign{};
  std::array<bool, 3> row_used{};
  for (int k = 0; k < 3; ++k) {
    int found = -1;
    for (int r = 0; r < 3; ++r) {
      const double value = joint.origin.rotation(r, k);
      if (std::abs(std::abs(value) - 1.0) <= kTolerance) {
        if (found >= 0)
          found = 3;  // two unit entries: not a permutation
        else
          found = r;
      } else if (std::abs(value) > kTolerance) {
        found = 3;
      }
    }
    const std::size_t row = static_cast<std::size_t>(found);
    if (found < 0 || found > 2 || row_used[row]) {
      joint.origin_is_signed_permutation = false;
      return;
    }
    row_used[row] = true;
    source[static_cast<std::size_t>(k)] = found;
    sign[static_cast<std::size_t>(k)] = joint.origin.rotation(found, k) > 0.0 ? 1.0 : -1.0;
    snapped(found, k) = sign[static_cast<std::size_t>(k)];
  }
  joint.origin.rotation = snapped;
  joint.column_source = source;
  joint.column_sign = sign;
  joint.origin_is_signed_permutation = true;
}

void forwardKinematics(const Model& model, Data& data, const JointVector& q) {
  data.q = q;
  Transform parent;
  for (int i = 0; i < kDof; ++i) {
    const Joint& joint = model.joints[static_cast<std::size_t>(i)];
    Transform& pose = data.joint_pose[static_cast<std::size_t>(i)];
    pose.translation = parent.rotation * joint.origin.translation + parent.translation;
    Matrix3 origin_rotation;
    if (joint.origin_is_signed_permutation) {
      for (std::size_t k = 0; k < 3; ++k) {
        origin_rotation.col(static_cast<int>(k)) =
            joint.column_sign[k] * parent.rotation.col(joint.column_source[k]);
      }
    } else {
      origin_rotation.noalias() = parent.rotation * joint.origin.rotation;
    }
    pose.rotation = rotateAboutAxis(origin_rotation, joint.axis, q[i]);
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
