#pragma once
// core::RobotIo over the lockstep plant: what CanRobotIo is to the CAN buses, for the closed-loop
// rig, so that the rig runs ControlCore::step on exactly the input ius-control builds
// (core::coreInputFromIo) and applies its requests the way ius-control's loop does.
//
// Contract, cycle by cycle (all RT-safe, nothing allocates):
//   - latch(sample) hands over what the lockstep loop read at the start of the cycle; read()
//     copies it out (joint positions and velocities, the F/T wrench minus the tare) and always
//     reports the joints: there is no bus between the plant and the core to lose them. Every
//     stamp is the sample's time (fresh inputs), nowS() too.
//   - The drives are CiA 402 reduced to what the core relies on: disabled at construction (a
//     restarted controller), Operation Enabled from enableTorque() on (fault reset and the
//     state machine take no cycles here), disabled again by disableTorque(). While disabled the
//     torque sent is zero and the holding brakes engage (brakesEngaged()).
//   - tareFt() does what the ATI driver's tare does: the current untared reading becomes the
//     offset, so this reading and the following ones are relative to it.
//   - The F/T is saturated, and then not valid, when a component of the untared reading is
//     beyond the board's sensor range (force_range_n, torque_range_nm), as the driver decides.
#include <array>

#include "board/board.hpp"
#include "control/core/robot_io.hpp"
#include "drivers/ft/tool_gravity.hpp"
#include "sim/lockstep/lockstep_loop.hpp"

namespace ius::procedure {

class PlantRobotIo final : public core::RobotIo {
 public:
  explicit PlantRobotIo(const board::Board& board);

  // RT. The sample read() reports until the next latch().
  void latch(const sim::LoopSample& sample) noexcept;

  bool read(ipc::RobotStateSample& state) noexcept override;
  void sendTorque(const std::array<double, 7>& tau) noexcept override;
  double nowS() const noexcept override { return sample_.time_s; }
  double jointsStampS() const noexcept override { return sample_.time_s; }
  double ftStampS() const noexcept override { return ft_expected_ ? sample_.time_s : 0.0; }
  bool ftExpected() const noexcept override { return ft_expected_; }
  bool ftValid() const noexcept override { return ft_expected_ && !saturated_; }
  bool ftSaturated() const noexcept override { return ft_expected_ && saturated_; }
  bool drivesEnabled() const noexcept override { return drives_enabled_; }
  void disableTorque() noexcept override { drives_enabled_ = false; }
  void enableTorque() noexcept override { drives_enabled_ = true; }
  void tareFt() noexcept override { tare_ = untared_; }

  // What reaches the plant this cycle: the torque last sent (zero while the drives are
  // disabled) and the holding brakes (engaged while they are disabled).
  const sim::JointVector& torque() const { return torque_; }
  bool brakesEngaged() const { return !drives_enabled_; }
  const ft::Wrench& tareOffset() const { return tare_; }

 private:
  bool ft_expected_ = false;
  double force_range_n_ = 0.0;  // 0: no range (never saturated)
  double torque_range_nm_ = 0.0;
  sim::LoopSample sample_;
  ft::Wrench untared_ = ft::Wrench::Zero();
  ft::Wrench tare_ = ft::Wrench::Zero();
  bool saturated_ = false;
  bool drives_enabled_ = false;
  sim::JointVector torque_ = sim::JointVector::Zero();
};

}  // namespace ius::procedure
