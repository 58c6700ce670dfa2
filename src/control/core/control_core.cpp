#include "control/core/control_core.hpp"

#include <algorithm>
#include <cmath>

#include "control/core/robot_io.hpp"
#include "control/model/model_builder.hpp"
#include "control/safety/probe_speed_zone.hpp"

namespace ius::core {

using runtime::CommandResult;
using runtime::CommandType;
using runtime::Refusal;

CoreInput coreInputFromIo(const RobotIo& io, const ipc::RobotStateSample& state, bool joints_ok,
                          std::int64_t cycle) noexcept {
  CoreInput in;
  in.cycle = cycle;
  in.time_s = io.nowS();
  in.state = &state;
  in.joints_ok = joints_ok;
  in.drives_enabled = io.drivesEnabled();
  in.ft_expected = io.ftExpected();
  in.ft_valid = io.ftValid();
  in.ft_saturated = io.ftSaturated();
  in.joints_stamp_s = io.jointsStampS();
  in.joints_newest_stamp_s = io.jointsNewestStampS();
  in.ft_stamp_s = io.ftStampS();
  return in;
}

void applyRequestsToIo(const CoreOutput& output, RobotIo& io) noexcept {
  if (output.request_tare) io.tareFt();
  if (output.request_enable) io.enableTorque();
  if (!output.torque_enabled) io.disableTorque();
}

const char* toString(TareState state) noexcept {
  switch (state) {
    case TareState::kNone:
      return "none";
    case TareState::kProvisional:
      return "provisional";
    case TareState::kStored:
      return "stored";
    case TareState::kVerified:
      return "verified";
  }
  return "unknown";
}

namespace {

bool isSurfaceMode(CommandType mode) {
  return mode == CommandType::kApproach || mode == CommandType::kContact ||
         mode == CommandType::kRaster;
}

CommandResult resultFor(const runtime::Command& command, Refusal refusal = Refusal::kNone,
                        int index = -1, double value = 0.0, double limit = 0.0) {
  CommandResult r;
  r.sequence = command.sequence;
  r.type = command.type;
  r.refusal = refusal;
  r.index = index;
  r.value = value;
  r.limit = limit;
  return r;
}

}  // namespace

ControlCore::ControlCore(const board::Board& board, surface::SurfaceSlot* slot)
    : robot_(model::buildModel(board)),
      controller_model_(controller::makeControllerModel(board, robot_)),
      safety_model_(safety::makeSafetyModel(board, robot_)),
      setpoints_(controller::setpointLimitsFromBoard(board)),
      slot_(slot),
      tool_gravity_(ft::ToolGravity(board)),
      joint_limits_(board.limits.joints),
      probe_speed_max_(board.limits.probe_speed_max_m_s),
      orientation_max_(board.limits.orientation_max_rad),
      lead_in_rate_(0.5 * board.scan.rotation.velocity) {
  controller::initControllerData(controller_model_, controller_data_);
  safety::initSafetyData(safety_model_, safety_data_);
  ft_frame_ = model::frameIndex(robot_, "ft_sensor");
  tcp_frame_ = model::frameIndex(robot_, "probe_tcp");
  if (ft_frame_ < 0) throw std::runtime_error("ius-control: the model has no ft_sensor frame");
  if (tcp_frame_ < 0) throw std::runtime_error("ius-control: the model has no probe_tcp frame");
  for (int i = 0; i < 7; ++i) joint_target_[i] = board.gains.nullspace.posture[i];
}

bool ControlCore::startSurfaceMode() noexcept {
  if (surface_ == nullptr || !have_q_ || !point_.valid) return false;
  // rho_d starts at the probe's own (s1, s2, d, psi): nothing jumps.
  const Eigen::Vector3d x_axis = controller_data_.tcp_pose.rotation.col(0);
  const double psi = std::atan2(-x_axis.dot(point_.frame.col(1)), x_axis.dot(point_.frame.col(0)));
  setpoints_.reset(controller::Vector4(point_.s.x(), point_.s.y(), point_.signed_distance, psi));
  setpoint_moving_ = false;
  // The tilt the probe has against the surface is led out, not stepped: a few degrees stepped at
  // the orientation stiffness is a torque step that throws the tip past the probe-speed watch.
  Eigen::Quaterniond error(controller::desiredProbeRotation(point_.frame, psi).transpose() *
                           controller_data_.tcp_pose.rotation);
  error.normalize();
  if (error.w() < 0.0) error.coeffs() = -error.coeffs();
  lead_in_eps_ = error.vec();
  const double angle = 2.0 * std::asin(std::min(1.0, lead_in_eps_.norm()));
  lead_in_duration_s_ = std::max(kLeadInMinS, angle / lead_in_rate_);
  lead_in_elapsed_s_ = 0.0;
  // The null-space posture becomes the configuration the arm is in: otherwise the switch from
  // the joint hold pulls the elbow towards the board's posture at once.
  controller_model_.posture = q_;
  return true;
}

CommandResult ControlCore::checkMotionAllowed(const runtime::Command& command) const noexcept {
  if (restarted_ && !reset_pending_) return resultFor(command, Refusal::kRestarted);
  if (safety_data_.state != safety::SafetyState::kNormal) {
    return resultFor(command, Refusal::kSafetyLatched, -1, static_cast<double>(safety_data_.state));
  }
  if (!have_q_ || !joints_ok_) return resultFor(command, Refusal::kNoFeedback);
  if (reset_pending_ || !drives_enabled_) return resultFor(command, Refusal::kDrivesDisabled);
  return resultFor(command);
}

CommandResult ControlCore::checkSurfaceCommand(const runtime::Command& command) const noexcept {
  if (surface_ == nullptr) return resultFor(command, Refusal::kNoMesh);
  if (!point_.valid) return resultFor(command, Refusal::kNotOnSurface);
  if (tare_ != TareState::kVerified) return resultFor(command, Refusal::kNotTared);
  if ((command.type == CommandType::kRaster || command.type == CommandType::kPath) &&
      mode_ != CommandType::kContact && mode_ != CommandType::kRaster) {
    return resultFor(command, Refusal::kNotInContactMode);
  }
  // The orientation watch runs in every surface mode: a start it would trip at once is refused.
  const Eigen::Vector3d probe_axis = controller_data_.tcp_pose.rotation.col(2);
  const double deviation = std::acos(std::clamp(-probe_axis.dot(point_.normal), -1.0, 1.0));
  if (deviation > orientation_max_) {
    return resultFor(command, Refusal::kOrientation, -1, deviation, orientation_max_);
  }
  return resultFor(command);
}

CommandResult ControlCore::checkMove(const runtime::Command& command) noexcept {
  // The move is a smoothstep q(u) = q0 + (3u^2 - 2u^3) dq over T: its peak joint velocity is
  // 1.5 |dq| / T (at u = 1/2) and its peak acceleration 6 |dq| / T^2 (at the ends). The
  // acceleration is held to the braking deceleration the joint-position watch assumes.
  const double duration = command.duration_s;
  model::JointVector delta;
  for (int i = 0; i < 7; ++i) {
    const double target = command.joints_rad[i];
    if (!(target >= joint_limits_.position_min(i) && target <= joint_limits_.position_max(i))) {
      const double limit = target < joint_limits_.position_min(i) ? joint_limits_.position_min(i)
                                                                  : joint_limits_.position_max(i);
      return resultFor(command, Refusal::kJointPosition, i, target, limit);
    }
    delta[i] = target - q_[i];
  }
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    return resultFor(command, Refusal::kJointVelocity, 0, INFINITY, joint_limits_.velocity_max(0));
  }
  for (int i = 0; i < 7; ++i) {
    const double velocity = 1.5 * std::abs(delta[i]) / duration;
    const double velocity_limit = kMovePlanningMargin * joint_limits_.velocity_max(i);
    if (!(velocity <= velocity_limit)) {
      return resultFor(command, Refusal::kJointVelocity, i, velocity, velocity_limit);
    }
    const double acceleration = 6.0 * std::abs(delta[i]) / (duration * duration);
    const double acceleration_limit = kMovePlanningMargin * joint_limits_.braking_decel(i);
    if (!(acceleration <= acceleration_limit)) {
      return resultFor(command, Refusal::kJointAcceleration, i, acceleration, acceleration_limit);
    }
  }
  // The probe's speed along the path, sampled, against the safety monitor's probe-speed watch
  // at each sample's place (the free-space speed away from the tissue box).
  constexpr int kSamples = 16;
  const model::FrameIndex camera = safety_model_.camera_frame;
  std::array<Eigen::Vector3d, kSamples + 1> tcp, camera_position;
  std::array<double, kSamples + 1> speed{};
  for (int k = 0; k <= kSamples; ++k) {
    const double u = static_cast<double>(k) / kSamples;
    const model::JointVector q = q_ + (u * u * (3.0 - 2.0 * u)) * delta;
    const model::JointVector qdot = (6.0 * u * (1.0 - u) / duration) * delta;
    model::forwardKinematics(robot_, move_check_, q);
    model::frameJacobian(robot_, move_check_, tcp_frame_, move_jacobian_);
    tcp[k] = model::framePose(robot_, move_check_, tcp_frame_).translation;
    camera_position[k] =
        camera >= 0 ? model::framePose(robot_, move_check_, camera).translation : tcp[k];
    speed[k] = (move_jacobian_.topRows<3>() * qdot).norm();
  }
  double worst_ratio = 0.0, worst_speed = 0.0, worst_limit = 0.0;
  for (int k = 1; k < kSamples; ++k) {
    const double limit =
        kMovePlanningMargin * safety::sampledPathLimit(safety_model_.limits, tcp.data(),
                                                       camera_position.data(), kSamples + 1, k);
    if (!(speed[k] / limit <= worst_ratio)) {
      worst_ratio = speed[k] / limit;
      worst_speed = speed[k];
      worst_limit = limit;
    }
  }
  if (!(worst_ratio <= 1.0))
    return resultFor(command, Refusal::kProbeSpeed, -1, worst_speed, worst_limit);
  return resultFor(command);
}

ApplyOutcome ControlCore::applySurface(const runtime::Command& command) noexcept {
  ApplyOutcome outcome;
  outcome.result = checkSurfaceCommand(command);
  if (outcome.result.refusal != Refusal::kNone) return outcome;
  // Continue from the current setpoint if already on the surface, else from the probe.
  if (!isSurfaceMode(mode_) && !startSurfaceMode()) {
    outcome.result = resultFor(command, Refusal::kNotOnSurface);
    return outcome;
  }
  controller::PushResult r = controller::PushResult::kOk;
  if (command.type == CommandType::kApproach) {
    r = setpoints_.pushApproach(controller::Vector2(command.s1_m, command.s2_m), command.height_m,
                                0.0, command.psi_rad);
  } else if (command.type == CommandType::kContact) {
    r = setpoints_.pushDepth(command.distance_m);
  } else {
    const runtime::RasterPattern& p = command.raster;
    controller::RasterSpec spec;
    spec.start = controller::Vector2(p.s1_start_m, p.s2_start_m);
    spec.line_length_m = p.length_m;
    spec.line_spacing_m = p.spacing_m;
    spec.line_count =
        p.spacing_m > 0.0 ? static_cast<int>(std::floor(p.width_m / p.spacing_m + 1e-9)) + 1 : 1;
    spec.speed_m_s = p.speed_m_s;
    r = setpoints_.pushRaster(spec);
  }
  if (r != controller::PushResult::kOk) {
    outcome.result = resultFor(command, Refusal::kSetpointRejected, -1, static_cast<double>(r));
    return outcome;
  }
  mode_ = command.type;
  return outcome;
}

ApplyOutcome ControlCore::applyPath(const runtime::Command& command) noexcept {
  ApplyOutcome outcome;
  outcome.result = checkSurfaceCommand(command);  // in contact: the setpoints are running
  if (outcome.result.refusal != Refusal::kNone) return outcome;
  const runtime::PathPoints& path = command.path;
  const std::size_t free = setpoints_.freeSlots();
  if (path.count < 1 || static_cast<std::size_t>(path.count) > free) {
    outcome.result = resultFor(command, Refusal::kWaypointsFull, static_cast<int>(free),
                               static_cast<double>(path.count),
                               static_cast<double>(controller::SetpointGenerator::kCapacity));
    return outcome;
  }
  // The parser checked these; the RT side does not trust a command it did not parse. All or
  // none: every point is checked before any is queued.
  if (!(path.speed_m_s > 0.0 && path.speed_m_s <= probe_speed_max_)) {
    outcome.result = resultFor(command, Refusal::kSetpointRejected, -1,
                               static_cast<double>(controller::PushResult::kBadSpeed));
    return outcome;
  }
  for (int i = 0; i < path.count; ++i) {
    if (!std::isfinite(path.s1_m[i]) || !std::isfinite(path.s2_m[i])) {
      outcome.result = resultFor(command, Refusal::kSetpointRejected, i,
                                 static_cast<double>(controller::PushResult::kNonFinite));
      return outcome;
    }
  }
  const double d = setpoints_.finalTarget()(2);
  const double psi = setpoints_.finalTarget()(3);
  for (int i = 0; i < path.count; ++i) {
    setpoints_.push({controller::Vector4(path.s1_m[i], path.s2_m[i], d, psi), path.speed_m_s});
  }
  return outcome;  // the mode stays contact (or raster)
}

ApplyOutcome ControlCore::startReset(const runtime::Command& command) noexcept {
  ApplyOutcome outcome;
  if (!have_q_ || !joints_ok_) {
    outcome.result = resultFor(command, Refusal::kNoFeedback);
    return outcome;
  }
  if (reset_pending_) {  // one reset at a time: the earlier one answers first
    outcome.result = resultFor(command, Refusal::kDrivesDisabled);
    return outcome;
  }
  safety::safetyReset(safety_data_, cycle_);
  stop_requested_ = false;
  reset_pending_ = true;
  enable_requested_ = false;
  reset_result_ = resultFor(command);
  reset_deadline_s_ = time_s_ + kResetTimeout;
  hold_pending_ = true;  // hold where the brakes hold it: nothing moves
  mode_ = CommandType::kHold;
  outcome.pending = true;
  return outcome;
}

ApplyOutcome ControlCore::apply(const runtime::Command& command) noexcept {
  ApplyOutcome outcome;
  outcome.result = resultFor(command);
  switch (command.type) {
    case CommandType::kStop:
      requestStop();
      break;
    case CommandType::kReset:
      outcome = startReset(command);
      break;
    case CommandType::kStatus:
      break;
    case CommandType::kHold:
    case CommandType::kGravity:
    case CommandType::kMoveJoints:
    case CommandType::kApproach:
    case CommandType::kContact:
    case CommandType::kRaster:
    case CommandType::kPath:
      outcome.result = checkMotionAllowed(command);
      if (outcome.result.refusal != Refusal::kNone) break;
      if (command.type == CommandType::kHold) {
        hold_pending_ = true;
        mode_ = CommandType::kHold;
      } else if (command.type == CommandType::kGravity) {
        mode_ = CommandType::kGravity;
      } else if (command.type == CommandType::kMoveJoints) {
        outcome.result = checkMove(command);
        if (outcome.result.refusal != Refusal::kNone) break;
        move_start_ = q_;
        for (int i = 0; i < 7; ++i) joint_target_[i] = command.joints_rad[i];
        move_duration_s_ = command.duration_s;
        move_elapsed_s_ = 0.0;
        mode_ = CommandType::kMoveJoints;
      } else if (command.type == CommandType::kPath) {
        outcome = applyPath(command);
      } else {
        outcome = applySurface(command);
      }
      break;
  }
  if (!outcome.pending && outcome.result.refusal != Refusal::kNone) ++rejected_;
  return outcome;
}

std::size_t ControlCore::pendingWaypoints() const noexcept {
  if (!isSurfaceMode(mode_) || setpoints_.idle()) return 0;
  return setpoints_.queued() + (setpoint_moving_ ? 1 : 0);
}

bool ControlCore::takeDeferredResult(CommandResult& result) noexcept {
  if (!deferred_ready_) return false;
  result = deferred_;
  deferred_ready_ = false;
  return true;
}

void ControlCore::finishReset(const CoreInput& input, CoreOutput& output) noexcept {
  if (!reset_pending_) return;
  if (!enable_requested_) {
    output.request_enable = true;
    enable_requested_ = true;
    return;
  }
  if (input.drives_enabled && input.joints_ok) {
    reset_pending_ = false;
    restarted_ = false;
    deferred_ = reset_result_;
    deferred_ready_ = true;
    return;
  }
  if (input.time_s > reset_deadline_s_) {
    reset_pending_ = false;
    deferred_ = reset_result_;
    deferred_.refusal = Refusal::kResetRefused;
    deferred_ready_ = true;
    ++rejected_;
  }
}

void ControlCore::updateTare(const CoreInput& input, CoreOutput& output) noexcept {
  if (!input.ft_valid || tare_ == TareState::kVerified) return;
  const bool at_rest = qdot_.cwiseAbs().maxCoeff() < kTareRestSpeed;
  const bool clear = point_.valid && point_.signed_distance > kTareClearance;
  // Verified: a surface model shows the probe clear of the tissue, at rest, not pressed by any
  // surface command. Provisional: the reset's moment, so forces are watched relative to it.
  const bool verified = clear && at_rest && !isSurfaceMode(mode_);
  const bool provisional = tare_ == TareState::kNone && reset_pending_;
  if (!verified && !provisional) return;
  output.request_tare = true;
  tool_gravity_.reset();  // the weight's reference is the tare's posture
  tare_ = verified ? TareState::kVerified : TareState::kProvisional;
}

void ControlCore::step(const CoreInput& input, CoreOutput& output) noexcept {
  output = CoreOutput{};
  cycle_ = input.cycle;
  time_s_ = input.time_s;
  joints_ok_ = input.joints_ok;
  drives_enabled_ = input.drives_enabled;
  const ipc::RobotStateSample& s = *input.state;
  for (int i = 0; i < 7; ++i) {
    q_[i] = s.q[i];
    qdot_[i] = s.qdot[i];
  }
  // Before the first complete feedback there is nothing to control or monitor.
  if (!have_q_ && !input.joints_ok) return;
  have_q_ = true;
  if (hold_pending_ && input.joints_ok) {
    joint_target_ = q_;
    hold_pending_ = false;
  }
  if (slot_ != nullptr) surface_ = slot_->acquire();
  if (surface_ != mesh_seen_) {  // a new surface model reached the RT loop: its age starts
    mesh_seen_ = surface_;
    mesh_stamp_s_ = input.time_s;
  }

  controller::updateKinematics(controller_model_, controller_data_, q_);
  point_.valid = false;
  if (surface_ != nullptr) {
    surface::closestPoint(*surface_, scratch_, controller_data_.tcp_pose.translation, point_);
  }
  finishReset(input, output);
  updateTare(input, output);

  // Restarted (or a refused reset): the drives stay disabled, the brakes hold the arm.
  if (restarted_ && !reset_pending_) {
    output.normal_force_n = 0.0;
    return;
  }

  controller::ControllerInput in;
  in.q = q_;
  in.qdot = qdot_;
  const bool surface_mode = isSurfaceMode(mode_);
  if (surface_mode) {
    setpoints_.step(controller_model_.period_s, setpoint_);
    setpoint_moving_ = !setpoints_.idle();  // after a step, idle == no segment under way
    in.mode = controller::ControlMode::kSurfaceImpedance;
    in.surface_point = &point_;
    in.surface.position = setpoint_.position.head<3>();
    in.surface.velocity = setpoint_.velocity.head<3>();
    in.surface.psi = setpoint_.position[3];
    lead_in_elapsed_s_ =
        std::min(lead_in_elapsed_s_ + controller_model_.period_s, lead_in_duration_s_);
    const double u = lead_in_elapsed_s_ / lead_in_duration_s_;
    in.surface.eps = (1.0 - u * u * (3.0 - 2.0 * u)) * lead_in_eps_;
  } else if (mode_ == CommandType::kGravity) {
    in.mode = controller::ControlMode::kGravityCompensation;
  } else {
    in.mode = controller::ControlMode::kJointImpedance;
    in.joint.position = joint_target_;
    if (mode_ == CommandType::kMoveJoints) {
      // Smoothstep from the start to the target over the duration (rest to rest).
      move_elapsed_s_ = std::min(move_elapsed_s_ + controller_model_.period_s, move_duration_s_);
      const double u = move_elapsed_s_ / move_duration_s_;
      const double blend = u * u * (3.0 - 2.0 * u);
      const double rate = 6.0 * u * (1.0 - u) / move_duration_s_;
      in.joint.position = move_start_ + blend * (joint_target_ - move_start_);
      in.joint.velocity = rate * (joint_target_ - move_start_);
    }
  }
  controller::ControllerOutput out;
  controller::controllerStep(controller_model_, controller_data_, in, out);

  // The F/T force into the base frame with the measured kinematics. The I/O tared the sensor
  // (provisionally at reset, verified out of contact); the probe's weight change since then
  // (it tilts) is removed here.
  const model::Transform sensor = model::framePose(robot_, controller_data_.robot, ft_frame_);
  ft::Wrench reading;
  for (int k = 0; k < 6; ++k) reading[k] = s.wrench[k];
  const bool tared_reading = tare_ != TareState::kNone && !output.request_tare;
  const ft::Wrench contact =
      input.ft_valid && tared_reading ? tool_gravity_.apply(reading, sensor.rotation) : reading;
  safety::SafetyInput si;
  si.cycle = input.cycle;
  si.time_s = input.time_s;
  si.q = q_;
  si.qdot = qdot_;
  si.tau_command = out.tau;
  si.ft_expected = input.ft_expected;
  // An untared reading carries the sensor's bias and the tool's weight: not a contact force.
  si.ft_valid = input.ft_valid && tared_reading;
  si.ft_saturated = input.ft_saturated;
  si.force = sensor.rotation * contact.head<3>();
  si.surface_point = surface_ != nullptr ? &point_ : nullptr;
  si.surface_mode = surface_mode;
  si.stamps = {input.joints_stamp_s, input.ft_stamp_s, mesh_stamp_s_, input.command_stamp_s,
               input.joints_newest_stamp_s};
  si.overrun = input.overrun;
  si.operator_stop = stop_requested_;
  // The drives were up with torque on last cycle: one dropping out now is a fault.
  si.drive_disabled = torque_expected_ && !input.drives_enabled;
  si.kinematics = &controller_data_.robot;  // this cycle's, for q_
  safety::SafetyOutput so;
  safety::safetyStep(safety_model_, safety_data_, si, so);
  stop_requested_ = false;  // latched by the monitor now
  torque_expected_ = so.torque_enabled && input.drives_enabled && !reset_pending_;
  if (so.torque_enabled) {
    controller::noteAppliedTorque(controller_data_, so.tau);
  } else {
    // Torque off, the brakes hold the arm: when the drives come back they must take the hold
    // torque at once (the brakes release), not ramp it up from zero while the arm sags.
    controller_data_.has_previous = false;
  }
  if (so.state != safety::SafetyState::kNormal && reset_pending_ && !input.drives_enabled) {
    // A watch tripped while the drives were coming up: the reset fails, torque stays off.
    reset_deadline_s_ = -1.0;
  }

  for (int i = 0; i < 7; ++i) output.tau[i] = so.tau[i];
  output.torque_enabled = so.torque_enabled;
  output.safety = so.state;
  output.normal_force_n = so.normal_force;
  output.in_contact = point_.valid && so.normal_force > 0.1;
}

}  // namespace ius::core
