#pragma once
// base_T_probe from the measured joints: the robot model's FK of the probe_tcp frame. The
// recorder's pose source on the robot (the sim plant and the real arm alike).
#include <Eigen/Geometry>
#include <string>

#include "control/model/model.hpp"

namespace ius::ultrasound {

class FkProbePose {
 public:
  // Throws std::invalid_argument naming the frame when the model has no such frame.
  FkProbePose(const model::Model& model, const std::string& probe_frame = "probe_tcp");

  Eigen::Isometry3d operator()(const model::JointVector& q);

 private:
  const model::Model& model_;
  model::Data data_;
  model::FrameIndex frame_;
};

}  // namespace ius::ultrasound
