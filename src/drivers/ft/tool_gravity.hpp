#pragma once
// The weight of what the F/T sensor carries (the board's payloads marked on_ft_sensor: the
// probe), as the sensor reads it. A tare at start-up removes the sensor's bias and the tool's
// weight *at that posture*; when the probe then tilts, the weight turns in the sensor frame
// (0.35 kg tilted 20 deg reads 1.2 N sideways) and would pass for contact. The compensation
// removes that change, with the sensor's orientation from the measured kinematics.
// Allocation-free after construction.
#include <Eigen/Core>

#include "board/board.hpp"
#include "drivers/ft/ati_netft_can.hpp"

namespace ius::ft {

class ToolGravity {
 public:
  // From the board's payloads and the F/T sensor's pose on the flange (no sensor: no tool).
  // gravity: base frame, m/s^2 (the board's robot.gravity by default).
  explicit ToolGravity(const board::Board& board);
  ToolGravity(const board::Board& board, const Eigen::Vector3d& gravity);

  // The tool's weight in the sensor frame (force N, moment Nm about the sensor origin) for the
  // sensor's axes in the base frame.
  Wrench inSensorFrame(const Eigen::Matrix3d& sensor_rotation) const noexcept;

  double massKg() const { return mass_kg_; }
  const Eigen::Vector3d& comInSensor() const { return com_in_sensor_; }

 private:
  double mass_kg_ = 0.0;
  Eigen::Vector3d com_in_sensor_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_ = Eigen::Vector3d(0.0, 0.0, -9.81);
};

class ToolGravityCompensation {
 public:
  explicit ToolGravityCompensation(const ToolGravity& tool) : tool_(tool) {}
  // The next apply() is at the tare's posture (call when the sensor is tared).
  void reset() noexcept { have_reference_ = false; }
  // The contact wrench from a tared reading: minus the tool weight's change since the tare.
  Wrench apply(const Wrench& tared, const Eigen::Matrix3d& sensor_rotation) noexcept;

 private:
  ToolGravity tool_;
  bool have_reference_ = false;
  Wrench reference_ = Wrench::Zero();
};

}  // namespace ius::ft
