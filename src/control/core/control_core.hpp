#pragma once
// The control work of one RT cycle, independent of where the inputs come from: operator
// commands -> setpoints and mode; surface query on the current mesh (SurfaceSlot); the impedance
// controller; the safety monitor on the base-frame contact force; the torque to send.
// Statically allocated after construction; step() and apply() never allocate, lock or throw.
//
// Operator contract (docs/safety-concept.md):
//   - The core starts `restarted`: torque off (drives disabled, brakes on) and every motion
//     refused until `reset`. A restart never moves the arm by itself.
//   - `reset` clears a latched stop and re-enables the drives through CiA 402 (the I/O's
//     enable: fault reset, switch on, enable operation). Its result is known only when the drives
//     report Operation Enabled (ok) or the reset timeout passes (refused, torque stays off):
//     apply() returns pending and the result comes out of takeDeferredResult().
//   - `stop` (requestStop(), also on SIGTERM/SIGINT) is the safety monitor's category-1 stop:
//     damped to rest, then torque off, latched until `reset`.
//   - Every other command is checked against its preconditions (state, drives, mesh, tare,
//     orientation, joint limits of the whole move) and refused with the reason, or applied.
//   - `path` appends its points to the surface setpoints at the last queued d and psi, only in
//     contact (after `contact` or `raster`), all or none (refused when they do not fit in the
//     free waypoints); it does not change the mode.
//   - The F/T sensor is tared only with the probe verifiably out of contact (a surface model says
//     it is at least kTareClearance away, the arm at rest). Until then a provisional tare taken
//     at reset keeps force monitoring relative to that moment, and surface commands are refused.
#include <array>
#include <cstdint>

#include "board/board.hpp"
#include "control/controller/controller.hpp"
#include "control/controller/setpoint_generator.hpp"
#include "control/model/model.hpp"
#include "control/runtime/command.hpp"
#include "control/runtime/command_result.hpp"
#include "control/safety/safety_monitor.hpp"
#include "control/surface/closest_point.hpp"
#include "control/surface/surface_slot.hpp"
#include "drivers/ft/tool_gravity.hpp"
#include "ipc/robot_state_channel.hpp"

namespace ius::core {

struct CoreInput {
  std::int64_t cycle = 0;
  double time_s = 0.0;
  const ipc::RobotStateSample* state = nullptr;  // q, qdot, wrench (F/T sensor frame)
  bool joints_ok = false;              // every drive reporting (fresh feedback, heartbeat alive)
  bool drives_enabled = false;         // every drive in Operation Enabled (CiA 402)
  bool ft_expected = false;            // the board has an F/T sensor
  bool ft_valid = false;               // its reading is fresh and within range
  bool ft_saturated = false;           // its reading is at the sensor's range
  double joints_stamp_s = 0.0;         // receive times on the same clock as time_s (oldest joint)
  double joints_newest_stamp_s = 0.0;  // the newest joint's
  double ft_stamp_s = 0.0;
  double command_stamp_s = 0.0;  // the supervising client's last sign of life (command, status)
  bool overrun = false;          // the previous cycle missed its budget
};

class RobotIo;  // control/core/robot_io.hpp

// The cycle's input from what `io` just read into `state` (read() returned joints_ok): times
// and stamps on the I/O's clock. The caller sets `overrun` and `command_stamp_s`. RT-safe.
CoreInput coreInputFromIo(const RobotIo& io, const ipc::RobotStateSample& state, bool joints_ok,
                          std::int64_t cycle) noexcept;

struct CoreOutput {
  std::array<double, 7> tau{};
  bool torque_enabled = false;
  bool request_enable = false;  // the I/O must bring the drives to Operation Enabled
  bool request_tare = false;    // the I/O must tare the F/T sensor on this reading
  safety::SafetyState safety = safety::SafetyState::kNormal;
  double normal_force_n = 0.0;
  bool in_contact = false;
};

// RT. Hands the step's requests to the I/O, in the order they must take effect: the tare (on this
// reading), the drives' enable (a reset), then torque off. Every loop over a RobotIo calls it.
void applyRequestsToIo(const CoreOutput& output, RobotIo& io) noexcept;

// What apply() did: applied or refused now (result), or the result comes later (pending).
struct ApplyOutcome {
  bool pending = false;
  runtime::CommandResult result;
};

// kStored: a verified tare from an earlier run, loaded with its age (absolute forces, but not
// verified for this run: surface commands still wait for a verified one).
enum class TareState : std::uint8_t { kNone, kProvisional, kStored, kVerified };
const char* toString(TareState state) noexcept;

class ControlCore {
 public:
  // Probe-to-surface distance above which the probe counts as verifiably out of contact.
  static constexpr double kTareClearance = 0.003;  // m: perceived meshes are good to ~1 mm
  // Joint speed below which the arm counts as at rest for a tare.
  static constexpr double kTareRestSpeed = 0.01;  // rad/s
  // A move_joints is planned to at most this share of the watches' limits (tracking margin).
  static constexpr double kMovePlanningMargin = 0.8;
  static constexpr double kLeadInMinS = 0.25;   // the shortest orientation lead-in
  static constexpr double kResetTimeout = 0.5;  // s for the drives to report Operation Enabled

  // Throws the model / controller / safety config errors naming the field. Not RT.
  ControlCore(const board::Board& board, surface::SurfaceSlot* slot);

  // RT. A command from the operator ring (stop included, though it has its own path).
  ApplyOutcome apply(const runtime::Command& command) noexcept;
  // RT. The operator's stop (the stop channel, a signal): latched at the next step().
  void requestStop() noexcept { stop_requested_ = true; }
  // Not RT, before the first step: the I/O carries a stored tare.
  void useStoredTare() noexcept { tare_ = TareState::kStored; }
  // RT. One cycle.
  void step(const CoreInput& input, CoreOutput& output) noexcept;
  // RT. The result of a pending command, once known (true once per result).
  bool takeDeferredResult(runtime::CommandResult& result) noexcept;

  runtime::CommandType mode() const { return mode_; }
  bool restarted() const { return restarted_; }
  bool resetPending() const { return reset_pending_; }
  TareState tare() const { return tare_; }
  const safety::SafetyData& safetyData() const { return safety_data_; }
  const controller::ControllerData& controllerData() const { return controller_data_; }
  // Joint-space hold target (hold / move_joints).
  const model::JointVector& jointTarget() const { return joint_target_; }
  std::uint64_t rejectedCommands() const { return rejected_; }

  // Read-only views for the in-process rigs that close the loop over a plant (the closed-loop
  // rig, the harness) and for their traces; the RT loop does not need them.
  const controller::ControllerModel& controllerModel() const { return controller_model_; }
  const controller::SetpointGenerator& setpoints() const { return setpoints_; }
  // rho_d (s1, s2, d, psi) with its derivatives, as the last surface-mode cycle stepped it.
  const controller::Setpoint& setpoint() const { return setpoint_; }
  // Waypoints the setpoint generator has left: queued, + 1 while a segment is under way; 0 when
  // idle or not in a surface mode (`status` setpoints=<n>). RT-safe.
  std::size_t pendingWaypoints() const noexcept;

 private:
  bool startSurfaceMode() noexcept;  // resets the setpoints to the probe's own rho
  runtime::CommandResult checkMotionAllowed(const runtime::Command& command) const noexcept;
  runtime::CommandResult checkSurfaceCommand(const runtime::Command& command) const noexcept;
  runtime::CommandResult checkMove(const runtime::Command& command) noexcept;
  ApplyOutcome applySurface(const runtime::Command& command) noexcept;
  ApplyOutcome applyPath(const runtime::Command& command) noexcept;
  ApplyOutcome startReset(const runtime::Command& command) noexcept;
  void finishReset(const CoreInput& input, CoreOutput& output) noexcept;
  void updateTare(const CoreInput& input, CoreOutput& output) noexcept;

  model::Model robot_;
  controller::ControllerModel controller_model_;
  controller::ControllerData controller_data_;
  safety::SafetyModel safety_model_;
  safety::SafetyData safety_data_;
  controller::SetpointGenerator setpoints_;
  controller::Setpoint setpoint_;  // the last one stepped (setpoint())
  bool setpoint_moving_ = false;   // a segment under way after the last step (pendingWaypoints)
  surface::SurfaceSlot* slot_;
  const surface::SurfaceModel* surface_ = nullptr;
  surface::QueryScratch scratch_;
  surface::SurfacePoint point_;
  model::FrameIndex ft_frame_ = -1;
  model::FrameIndex tcp_frame_ = -1;
  ft::ToolGravityCompensation tool_gravity_;
  board::JointLimits joint_limits_;
  double probe_speed_max_ = 0.0;
  double orientation_max_ = 0.0;
  // The orientation lead-in of a surface mode: eps_d from the probe's own error at the start
  // (lead_in_eps_) to 0 by a smoothstep over lead_in_duration_s_, turning at most half the
  // board's scan.rotation velocity on average.
  double lead_in_rate_ = 0.0;  // rad/s
  Eigen::Vector3d lead_in_eps_ = Eigen::Vector3d::Zero();
  double lead_in_elapsed_s_ = 0.0;
  double lead_in_duration_s_ = 1.0;
  model::Data move_check_;  // scratch for checking a move's probe speed
  model::Jacobian move_jacobian_ = model::Jacobian::Zero();

  runtime::CommandType mode_ = runtime::CommandType::kHold;
  bool restarted_ = true;
  bool stop_requested_ = false;
  bool reset_pending_ = false;
  bool enable_requested_ = false;  // this reset's enable went to the I/O
  runtime::CommandResult reset_result_;
  double reset_deadline_s_ = 0.0;
  bool deferred_ready_ = false;
  runtime::CommandResult deferred_;
  TareState tare_ = TareState::kNone;
  bool drives_enabled_ = false;
  bool torque_expected_ = false;  // the drives came up after the reset and torque is on
  bool joints_ok_ = false;
  double time_s_ = 0.0;
  const surface::SurfaceModel* mesh_seen_ = nullptr;
  double mesh_stamp_s_ = 0.0;  // when the current surface model reached the RT loop
  bool have_q_ = false;
  bool hold_pending_ = true;  // capture the hold target at the next measured q
  model::JointVector q_ = model::JointVector::Zero();
  model::JointVector qdot_ = model::JointVector::Zero();
  model::JointVector joint_target_ = model::JointVector::Zero();
  model::JointVector move_start_ = model::JointVector::Zero();
  double move_duration_s_ = 0.0;
  double move_elapsed_s_ = 0.0;
  std::int64_t cycle_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace ius::core
