#include "ultrasound/recording/fk_probe_pose.hpp"

#include <stdexcept>

namespace ius::ultrasound {

FkProbePose::FkProbePose(const model::Model& model, const std::string& probe_frame)
    : model_(model), frame_(model::frameIndex(model, probe_frame)) {
  if (frame_ < 0) {
    throw std::invalid_argument("fk probe pose: probe_frame '" + probe_frame +
                                "' is not a frame of the robot model");
  }
}

Eigen::Isometry3d FkProbePose::operator()(const model::JointVector& q) {
  model::forwardKinematics(model_, data_, q);
  const model::Transform tcp = model::framePose(model_, data_, frame_);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = tcp.rotation;
  pose.translation() = tcp.translation;
  return pose;
}

}  // namespace ius::ultrasound
