#include "apps/control/control_core.hpp"

#include "apps/control/control_loop.hpp"

#include <cmath>

#include "control/model/model_builder.hpp"

namespace ius::apps {

using runtime::CommandType;

CoreInput coreInputFromIo(const RobotIo& io, const ipc::RobotStateSample& state, bool joints_ok,
                          std::int64_t cycle) noexcept {
  CoreInput in;
  in.cycle = cycle;
  in.time_s = io.nowS();
  in.state = &state;
  in.joints_ok = joints_ok;
  in.ft_valid = io.ftValid();
  in.joints_stamp_s = io.jointsStampS();
  in.joints_newest_stamp_s = io.jointsNewestStampS();
  in.ft_stamp_s = io.ftStampS();
  return in;
}

ControlCore::ControlCore(const board::Board& board, surface::SurfaceSlot* slot)
    : robot_(model::buildModel(board)),
      controller_model_(controller::makeControllerModel(board, robot_)),
      safety_model_(safety::makeSafetyModel(board, robot_)),
      setpoints_(controller::setpointLimitsFromBoard(board)),
      slot_(slot),
      tool_gravity_(ft::ToolGravity(board)) {
  controller::initControllerData(controller_model_, controller_data_);
  safety::initSafetyData(safety_model_, safety_data_);
  ft_frame_ = model::frameIndex(robot_, "ft_sensor");
  if (ft_frame_ < 0) throw std::runtime_error("ius-control: the model has no ft_sensor frame");
  for (int i = 0; i < 7; ++i) joint_target_[i] = board.gains.nullspace.posture[i];
}

bool ControlCore::startSurfaceMode() noexcept {
  if (surface_ == nullptr || !have_q_ || !point_.valid) return false;
  // rho_d starts at the probe's own (s1, s2, d, psi): nothing jumps.
  const Eigen::Vector3d x_axis = controller_data_.tcp_pose.rotation.col(0);
  const double psi = std::atan2(-x_axis.dot(point_.frame.col(1)), x_axis.dot(point_.frame.col(0)));
  setpoints_.reset(controller::Vector4(point_.s.x(), point_.s.y(), point_.signed_distance, psi));
  // The null-space posture becomes the configuration the arm is in: otherwise the switch from
  // the joint hold pulls the elbow towards the board's posture at once.
  controller_model_.posture = q_;
  return true;
}

bool ControlCore::apply(const runtime::Command& command) noexcept {
  bool ok = true;
  switch (command.type) {
    case CommandType::kHold:
    case CommandType::kStop:  // a held stop: joint impedance at the current q
      hold_pending_ = true;
      mode_ = CommandType::kHold;
      break;
    case CommandType::kGravity:
      mode_ = CommandType::kGravity;
      break;
    case CommandType::kMoveJoints:
      if (!have_q_) {
        ok = false;
        break;
      }
      move_start_ = q_;
      for (int i = 0; i < 7; ++i) joint_target_[i] = command.joints_rad[i];
      move_duration_s_ = std::max(command.duration_s, 1e-3);
      move_elapsed_s_ = 0.0;
      mode_ = CommandType::kMoveJoints;
      break;
    case CommandType::kApproach:
    case CommandType::kContact:
    case CommandType::kRaster: {
      // Continue from the current setpoint if already on the surface, else from the probe.
      const bool on_surface = mode_ == CommandType::kApproach || mode_ == CommandType::kContact ||
                              mode_ == CommandType::kRaster;
      if (!on_surface && !startSurfaceMode()) {
        ok = false;
        break;
      }
      controller::PushResult r = controller::PushResult::kOk;
      if (command.type == CommandType::kApproach) {
        r = setpoints_.pushApproach(controller::Vector2(command.s1_m, command.s2_m),
                                    command.height_m);
      } else if (command.type == CommandType::kContact) {
        r = setpoints_.pushDepth(command.distance_m);
      } else {
        const runtime::RasterPattern& p = command.raster;
        controller::RasterSpec spec;
        spec.start = controller::Vector2(p.s1_start_m, p.s2_start_m);
        spec.line_length_m = p.length_m;
        spec.line_spacing_m = p.spacing_m;
        spec.line_count = p.spacing_m > 0.0
                              ? static_cast<int>(std::floor(p.width_m / p.spacing_m + 1e-9)) + 1
                              : 1;
        spec.speed_m_s = p.speed_m_s;
        r = setpoints_.pushRaster(spec);
      }
      ok = r == controller::PushResult::kOk;
      if (ok) mode_ = command.type;
      break;
    }
    case CommandType::kReset:
      safety::safetyReset(safety_data_, cycle_);
      hold_pending_ = true;
      mode_ = CommandType::kHold;
      break;
    case CommandType::kStatus:
      break;
  }
  if (!ok) ++rejected_;
  return ok;
}

void ControlCore::step(const CoreInput& input, CoreOutput& output) noexcept {
  cycle_ = input.cycle;
  const ipc::RobotStateSample& s = *input.state;
  model::JointVector qdot;
  for (int i = 0; i < 7; ++i) {
    q_[i] = s.q[i];
    qdot[i] = s.qdot[i];
  }
  // Before the first complete feedback with every drive enabled there is nothing to control or
  // monitor (the drives apply no torque yet): the monitor starts with the robot.
  if (!have_q_ && !input.joints_ok) {
    output = CoreOutput{};
    return;
  }
  have_q_ = true;
  if (hold_pending_ && input.joints_ok) {
    joint_target_ = q_;
    hold_pending_ = false;
  }
  if (slot_ != nullptr) surface_ = slot_->acquire();

  controller::updateKinematics(controller_model_, controller_data_, q_);
  point_.valid = false;
  if (surface_ != nullptr) {
    surface::closestPoint(*surface_, scratch_, controller_data_.tcp_pose.translation, point_);
  }

  controller::ControllerInput in;
  in.q = q_;
  in.qdot = qdot;
  const bool surface_mode = mode_ == CommandType::kApproach || mode_ == CommandType::kContact ||
                            mode_ == CommandType::kRaster;
  if (surface_mode) {
    controller::Setpoint setpoint;
    setpoints_.step(controller_model_.period_s, setpoint);
    in.mode = controller::ControlMode::kSurfaceImpedance;
    in.surface_point = &point_;
    in.surface.position = setpoint.position.head<3>();
    in.surface.velocity = setpoint.velocity.head<3>();
    in.surface.psi = setpoint.position[3];
  } else if (mode_ == CommandType::kGravity || !have_q_) {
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

  // The F/T force into the base frame with the measured kinematics. The I/O tared the sensor on
  // its first valid sample; the probe's weight change since then (it tilts) is removed here.
  const model::Transform sensor = model::framePose(robot_, controller_data_.robot, ft_frame_);
  ft::Wrench reading;
  for (int k = 0; k < 6; ++k) reading[k] = s.wrench[k];
  const ft::Wrench contact =
      input.ft_valid ? tool_gravity_.apply(reading, sensor.rotation) : reading;
  safety::SafetyInput si;
  si.cycle = input.cycle;
  si.time_s = input.time_s;
  si.q = q_;
  si.qdot = qdot;
  si.tau_command = out.tau;
  si.ft_valid = input.ft_valid;
  si.force = sensor.rotation * contact.head<3>();
  si.surface_point = surface_ != nullptr ? &point_ : nullptr;
  si.surface_mode = surface_mode;
  si.stamps = {input.joints_stamp_s, input.ft_stamp_s, input.time_s, input.time_s,
               input.joints_newest_stamp_s};
  si.overrun = input.overrun;
  si.kinematics = &controller_data_.robot;  // this cycle's, for q_
  safety::SafetyOutput so;
  safety::safetyStep(safety_model_, safety_data_, si, so);
  controller::noteAppliedTorque(controller_data_, so.tau);

  for (int i = 0; i < 7; ++i) output.tau[i] = so.tau[i];
  output.torque_enabled = so.torque_enabled;
  output.safety = so.state;
  output.normal_force_n = so.normal_force;
  output.in_contact = point_.valid && so.normal_force > 0.1;
}

}  // namespace ius::apps
