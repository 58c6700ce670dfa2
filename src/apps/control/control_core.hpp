#pragma once
// The control work of one RT cycle, independent of where the inputs come from: operator
// commands -> setpoints and mode; surface query on the current mesh (SurfaceSlot); the impedance
// controller; the safety monitor on the base-frame contact force; the torque to send.
// Statically allocated after construction; step() and apply() never allocate, lock or throw.
#include <array>
#include <cstdint>

#include "board/board.hpp"
#include "control/controller/controller.hpp"
#include "control/controller/setpoint_generator.hpp"
#include "control/model/model.hpp"
#include "control/runtime/command.hpp"
#include "control/safety/safety_monitor.hpp"
#include "control/surface/closest_point.hpp"
#include "control/surface/surface_slot.hpp"
#include "drivers/ft/tool_gravity.hpp"
#include "ipc/robot_state_channel.hpp"

namespace ius::apps {

struct CoreInput {
  std::int64_t cycle = 0;
  double time_s = 0.0;
  const ipc::RobotStateSample* state = nullptr;  // q, qdot, wrench (F/T sensor frame, tared)
  bool joints_ok = false;                        // every drive enabled and reporting
  bool ft_valid = false;
  double joints_stamp_s = 0.0;         // receive times on the same clock as time_s (oldest joint)
  double joints_newest_stamp_s = 0.0;  // the newest joint's
  double ft_stamp_s = 0.0;
  bool overrun = false;  // the previous cycle missed its budget
};

class RobotIo;

// The cycle's input from what `io` just read into `state` (read() returned joints_ok): times
// and stamps on the I/O's clock. The caller sets `overrun`. RT-safe.
CoreInput coreInputFromIo(const RobotIo& io, const ipc::RobotStateSample& state, bool joints_ok,
                          std::int64_t cycle) noexcept;

struct CoreOutput {
  std::array<double, 7> tau{};
  bool torque_enabled = true;
  safety::SafetyState safety = safety::SafetyState::kNormal;
  double normal_force_n = 0.0;
  bool in_contact = false;
};

class ControlCore {
 public:
  // Throws the model / controller / safety config errors naming the field. Not RT.
  ControlCore(const board::Board& board, surface::SurfaceSlot* slot);

  // RT. A command from the operator ring. Returns false when it cannot apply now (e.g. a
  // surface command without a mesh); the mode is then unchanged.
  bool apply(const runtime::Command& command) noexcept;
  // RT. One cycle.
  void step(const CoreInput& input, CoreOutput& output) noexcept;

  runtime::CommandType mode() const { return mode_; }
  const safety::SafetyData& safetyData() const { return safety_data_; }
  const controller::ControllerData& controllerData() const { return controller_data_; }
  // Joint-space hold target (hold / move_joints).
  const model::JointVector& jointTarget() const { return joint_target_; }
  std::uint64_t rejectedCommands() const { return rejected_; }

 private:
  bool startSurfaceMode() noexcept;  // resets the setpoints to the probe's own rho

  model::Model robot_;
  controller::ControllerModel controller_model_;
  controller::ControllerData controller_data_;
  safety::SafetyModel safety_model_;
  safety::SafetyData safety_data_;
  controller::SetpointGenerator setpoints_;
  surface::SurfaceSlot* slot_;
  const surface::SurfaceModel* surface_ = nullptr;
  surface::QueryScratch scratch_;
  surface::SurfacePoint point_;
  model::FrameIndex ft_frame_ = -1;
  ft::ToolGravityCompensation tool_gravity_;
  runtime::CommandType mode_ = runtime::CommandType::kHold;
  bool have_q_ = false;
  bool hold_pending_ = true;  // capture the hold target at the next measured q
  model::JointVector q_ = model::JointVector::Zero();
  model::JointVector joint_target_ = model::JointVector::Zero();
  model::JointVector move_start_ = model::JointVector::Zero();
  double move_duration_s_ = 0.0;
  double move_elapsed_s_ = 0.0;
  std::int64_t cycle_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace ius::apps
