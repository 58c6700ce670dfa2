#include "drivers/ft/tool_gravity.hpp"

#include <Eigen/Geometry>

namespace ius::ft {

ToolGravity::ToolGravity(const board::Board& board) : ToolGravity(board, board.robot.gravity) {}

ToolGravity::ToolGravity(const board::Board& board, const Eigen::Vector3d& gravity)
    : gravity_(gravity) {
  if (!board.ft) return;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const board::Payload& payload : board.robot.payloads) {
    if (!payload.on_ft_sensor) continue;
    mass_kg_ += payload.mass_kg;
    moment += payload.mass_kg * payload.com_m;
  }
  if (mass_kg_ <= 0.0) return;
  // The CoM from flange into sensor coordinates: x_s = R^T (x_f - t).
  const board::Offset& mount = board.ft->on_flange;
  com_in_sensor_ = board::rotationFromRpy(mount.rpy).transpose() * (moment / mass_kg_ - mount.xyz);
}

Wrench ToolGravity::inSensorFrame(const Eigen::Matrix3d& sensor_rotation) const noexcept {
  Wrench wrench;
  const Eigen::Vector3d force = sensor_rotation.transpose() * (mass_kg_ * gravity_);
  wrench.head<3>() = force;
  wrench.tail<3>() = com_in_sensor_.cross(force);
  return wrench;
}

Wrench ToolGravityCompensation::apply(const Wrench& tared,
                                      const Eigen::Matrix3d& sensor_rotation) noexcept {
  const Wrench weight = tool_.inSensorFrame(sensor_rotation);
  if (!have_reference_) {
    reference_ = weight;
    have_reference_ = true;
  }
  return tared - (weight - reference_);
}

}  // namespace ius::ft
