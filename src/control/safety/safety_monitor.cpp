#include "control/safety/safety_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "control/safety/probe_speed_zone.hpp"

namespace ius::safety {
namespace {

[[noreturn]] void reject(const std::string& field, double value, const std::string& expected) {
  std::ostringstream message;
  message << "safety model: " << field << " = " << value << ", expected " << expected;
  throw SafetyConfigError(message.str());
}

void requirePositive(const std::string& field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) reject(field, value, "a finite value > 0");
}

std::size_t slot(Watch watch) {
  return static_cast<std::size_t>(watch);
}

SafetyState stateFor(Reaction reaction) {
  switch (reaction) {
    case Reaction::kRetreat:
      return SafetyState::kRetreat;
    case Reaction::kStop1:
      return SafetyState::kStop1;
    case Reaction::kStop0:
      return SafetyState::kStop0;
    default:
      return SafetyState::kNormal;
  }
}

// Collects this cycle's violations: logs rising edges and escalates the latched state.
class Evaluation {
 public:
  Evaluation(const SafetyModel& model, SafetyData& data, const SafetyInput& input,
             std::array<bool, kWatchCount>& now_active)
      : model_(model), data_(data), input_(input), now_active_(now_active) {}

  void check(Watch watch, bool violated, double value, double limit, int index = -1) {
    if (!violated) return;
    const Reaction reaction = model_.reaction[slot(watch)];
    if (reaction == Reaction::kWarn) warning = true;
    if (reaction == Reaction::kClamp) clamp = true;
    if (!now_active_[slot(watch)] && !data_.active[slot(watch)]) {
      // Once latched, a watch logs its first crossing only (unless it escalates): one dithering
      // at its threshold would otherwise fill the log and push out the causal events.
      const bool repeat = data_.state != SafetyState::kNormal &&
                          data_.logged_since_reset[slot(watch)] &&
                          stateFor(reaction) <= data_.state;
      if (repeat) {
        ++data_.repeat_crossings;
      } else {
        data_.log.record({input_.cycle, watch, reaction, index, value, limit});
        data_.logged_since_reset[slot(watch)] = true;
      }
    }
    now_active_[slot(watch)] = true;
    const SafetyState target = stateFor(reaction);
    if (target > escalation) {
      escalation = target;
      escalation_cause = watch;
    }
  }

  bool warning = false;
  bool clamp = false;
  SafetyState escalation = SafetyState::kNormal;
  Watch escalation_cause = Watch::kReset;

 private:
  const SafetyModel& model_;
  SafetyData& data_;
  const SafetyInput& input_;
  std::array<bool, kWatchCount>& now_active_;
};

JointVector clampToLimits(const JointVector& tau, const JointVector& limit) {
  return tau.cwiseMax(-limit).cwiseMin(limit);
}

}  // namespace

const char* toString(Watch watch) {
  static constexpr const char* kNames[] = {
      "contact_force_warn", "contact_force",  "total_force", "probe_speed",  "joint_position",
      "joint_velocity",     "joint_torque",   "workspace",   "keep_out",     "penetration",
      "orientation",        "joints_age",     "joint_lost",  "ft_age",       "mesh_age",
      "command_age",        "overrun",        "non_finite",  "ft_saturated", "operator_stop",
      "drive_disabled",     "joint_feedback", "reset"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == kWatchCount + 1);
  return kNames[static_cast<std::size_t>(watch)];
}

const char* toString(Reaction reaction) {
  static constexpr const char* kNames[] = {"warn", "clamp", "retreat", "stop1", "stop0"};
  return kNames[static_cast<std::size_t>(reaction)];
}

const char* toString(SafetyState state) {
  static constexpr const char* kNames[] = {"normal", "retreat", "stop1", "stop0"};
  return kNames[static_cast<std::size_t>(state)];
}

std::array<Reaction, kWatchCount> defaultReactions() {
  std::array<Reaction, kWatchCount> r{};
  r[slot(Watch::kContactForceWarn)] = Reaction::kWarn;
  r[slot(Watch::kContactForce)] = Reaction::kRetreat;
  r[slot(Watch::kTotalForce)] = Reaction::kRetreat;
  r[slot(Watch::kProbeSpeed)] = Reaction::kStop1;
  r[slot(Watch::kJointPosition)] = Reaction::kStop1;
  r[slot(Watch::kJointVelocity)] = Reaction::kStop1;
  r[slot(Watch::kJointTorque)] = Reaction::kClamp;
  r[slot(Watch::kWorkspace)] = Reaction::kStop1;
  r[slot(Watch::kKeepOut)] = Reaction::kStop1;
  r[slot(Watch::kPenetration)] = Reaction::kRetreat;
  r[slot(Watch::kOrientation)] = Reaction::kStop1;
  r[slot(Watch::kJointsAge)] = Reaction::kStop0;  // without fresh joints, damping is blind
  // One node lost: the others still report, so the arm is damped to rest on them (category 1)
  // while the lost drive falls back on its own fault reaction (brake).
  r[slot(Watch::kJointLost)] = Reaction::kStop1;
  r[slot(Watch::kFtAge)] = Reaction::kStop1;
  r[slot(Watch::kMeshAge)] = Reaction::kStop1;
  r[slot(Watch::kCommandAge)] = Reaction::kStop1;
  r[slot(Watch::kOverrun)] = Reaction::kStop0;  // the loop itself cannot be trusted to brake
  r[slot(Watch::kNonFinite)] = Reaction::kStop0;
  // A saturated sensor is a force-limit event: the force is at least the range, above every limit.
  r[slot(Watch::kFtSaturated)] = Reaction::kRetreat;
  r[slot(Watch::kOperatorStop)] = Reaction::kStop1;
  // One drive dropped out (its own fault reaction brakes it): the others are damped to rest.
  r[slot(Watch::kDriveDisabled)] = Reaction::kStop1;
  // A joint whose reading is wrong cannot be damped on: brakes at once.
  r[slot(Watch::kJointFeedback)] = Reaction::kStop0;
  return r;
}

SafetyModel makeSafetyModel(const board::Board& board, const model::Model& robot) {
  SafetyModel model;
  model.robot = robot;
  model.tcp_frame = model::frameIndex(robot, "probe_tcp");
  model.camera_frame = model::frameIndex(robot, "camera");
  if (model.tcp_frame < 0) reject("robot.frames.probe_tcp", -1, "a frame named probe_tcp");
  requirePositive("control.rate_hz", board.control.rate_hz);
  model.period_s = 1.0 / board.control.rate_hz;
  model.limits = board.limits;
  model.reaction = defaultReactions();
  const board::Limits& l = board.limits;
  requirePositive("limits.force.contact_warn_n", l.force.contact_warn_n);
  requirePositive("limits.force.contact_limit_n", l.force.contact_limit_n);
  if (l.force.contact_limit_n < l.force.contact_warn_n) {
    reject("limits.force.contact_limit_n", l.force.contact_limit_n, ">= contact_warn_n");
  }
  requirePositive("limits.force.total_limit_n", l.force.total_limit_n);
  requirePositive("limits.probe_speed_max_m_s", l.probe_speed_max_m_s);
  requirePositive("limits.penetration_max_m", l.penetration_max_m);
  requirePositive("limits.orientation_max_rad", l.orientation_max_rad);
  requirePositive("limits.retreat_distance_m", l.retreat_distance_m);
  requirePositive("limits.stop1_duration_s", l.stop1_duration_s);
  requirePositive("limits.joints.torque_rate_max_nm_per_s", l.joints.torque_rate_max_nm_per_s);
  for (int i = 0; i < 3; ++i) {
    if (!(l.workspace_max(i) > l.workspace_min(i))) {
      reject("limits.workspace.max[" + std::to_string(i) + "]", l.workspace_max(i),
             "> workspace.min");
    }
  }
  for (int i = 0; i < model::kDof; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    requirePositive("limits.joints.torque_max" + index, l.joints.torque_max(i));
    requirePositive("limits.joints.velocity_max" + index, l.joints.velocity_max(i));
    requirePositive("limits.joints.braking_decel" + index, l.joints.braking_decel(i));
  }
  const board::Vector6& k = board.gains.surface.stiffness;
  model.retreat_stiffness = std::max({k(0), k(1), k(2), 100.0});
  model.retreat_rot_stiffness = std::max({k(3), k(4), k(5), 5.0});
  // Critically damped for a nominal 2 kg / 0.02 kg m^2 effective probe inertia.
  model.retreat_damping = 2.0 * std::sqrt(model.retreat_stiffness * 2.0);
  model.retreat_rot_damping = 2.0 * std::sqrt(model.retreat_rot_stiffness * 0.02);
  model.joint_damping = board.gains.gravity_comp_damping;
  model.retreat_speed_m_s = 0.5 * board.limits.probe_speed_max_m_s;
  return model;
}

void initSafetyData(const SafetyModel&, SafetyData& data) {
  data.state = SafetyState::kNormal;
  data.cause = Watch::kReset;
  data.active.fill(false);
  data.logged_since_reset.fill(false);
  data.repeat_crossings = 0;
  data.consecutive_overruns = 0;
  data.has_previous = false;
  data.started = false;
  data.feedback_cycles = 0;
  data.feedback_integral.setZero();
  data.log.clear();
}

void safetyReset(SafetyData& data, std::int64_t cycle) {
  data.log.record(
      {cycle, Watch::kReset, Reaction::kWarn, -1, static_cast<double>(data.state), 0.0});
  data.state = SafetyState::kNormal;
  data.cause = Watch::kReset;
  data.active.fill(false);
  data.logged_since_reset.fill(false);
  data.consecutive_overruns = 0;
}

SafetyState safetyStep(const SafetyModel& model, SafetyData& data, const SafetyInput& input,
                       SafetyOutput& output) {
  const board::Limits& limits = model.limits;
  std::array<bool, kWatchCount> now_active{};
  Evaluation eval(model, data, input, now_active);
  if (!data.started) {
    data.started = true;
    data.start_time_s = input.time_s;
  }
  eval.check(Watch::kOperatorStop, input.operator_stop, 1.0, 0.0);
  eval.check(Watch::kDriveDisabled, input.drive_disabled, 0.0, 1.0);
  const bool finite = input.q.allFinite() && input.qdot.allFinite() &&
                      input.tau_command.allFinite() && (!input.ft_valid || input.force.allFinite());
  eval.check(Watch::kNonFinite, !finite, 0.0, 0.0);

  Vector3 tcp_velocity = Vector3::Zero();
  Vector3 tcp_angular = Vector3::Zero();
  const surface::SurfacePoint* point =
      input.surface_point != nullptr && input.surface_point->valid ? input.surface_point : nullptr;
  double normal_force = 0.0;
  if (finite) {
    const model::Data* robot = input.kinematics;
    if (robot == nullptr || robot->q != input.q) {
      model::forwardKinematics(model.robot, data.robot, input.q);
      model::computeGravity(model.robot, data.robot);
      robot = &data.robot;
    }
    data.tcp_pose = model::framePose(model.robot, *robot, model.tcp_frame);
    model::frameJacobian(model.robot, *robot, model.tcp_frame, data.tcp_jacobian);
    data.gravity_torque = robot->gravity_torque;
    tcp_velocity.noalias() = data.tcp_jacobian.topRows<3>() * input.qdot;
    tcp_angular.noalias() = data.tcp_jacobian.bottomRows<3>() * input.qdot;
    const Vector3 probe_axis = data.tcp_pose.rotation.col(2);
    const Vector3& p = data.tcp_pose.translation;

    // Forces: the normal is the surface's where known, else the probe axis.
    if (input.ft_valid) {
      const Vector3 normal = point != nullptr ? point->normal : Vector3(-probe_axis);
      normal_force = std::abs(input.force.dot(normal));
      const double total = input.force.norm();
      eval.check(Watch::kContactForceWarn, normal_force > limits.force.contact_warn_n, normal_force,
                 limits.force.contact_warn_n);
      eval.check(Watch::kContactForce, normal_force > limits.force.contact_limit_n, normal_force,
                 limits.force.contact_limit_n);
      eval.check(Watch::kTotalForce, total > limits.force.total_limit_n, total,
                 limits.force.total_limit_n);
    }
    // At its range the sensor no longer measures: the force is at least that, above the limit.
    eval.check(Watch::kFtSaturated, input.ft_saturated, input.force.norm(),
               limits.force.total_limit_n);
    // The camera is kept off the table and, with the tip, out of the near-tissue zone.
    Vector3 camera_position = Vector3::Zero();
    if (model.camera_frame >= 0) {
      camera_position = model::framePose(model.robot, *robot, model.camera_frame).translation;
    }
    const double speed = tcp_velocity.norm();
    const double speed_limit =
        probeSpeedLimitAt(limits, p, model.camera_frame >= 0 ? &camera_position : nullptr);
    eval.check(Watch::kProbeSpeed, speed > speed_limit, speed, speed_limit);

    const board::JointLimits& joints = limits.joints;
    for (int i = 0; i < model::kDof; ++i) {
      const double v = input.qdot(i);
      // Where the joint comes to rest if it starts braking now.
      const double stop = input.q(i) + v * std::abs(v) / (2.0 * joints.braking_decel(i));
      const bool outside = stop < joints.position_min(i) || stop > joints.position_max(i);
      eval.check(Watch::kJointPosition, outside, stop,
                 stop < joints.position_min(i) ? joints.position_min(i) : joints.position_max(i),
                 i);
      eval.check(Watch::kJointVelocity, std::abs(v) > joints.velocity_max(i), std::abs(v),
                 joints.velocity_max(i), i);
      eval.check(Watch::kJointTorque, std::abs(input.tau_command(i)) > joints.torque_max(i),
                 std::abs(input.tau_command(i)), joints.torque_max(i), i);
    }

    for (int axis = 0; axis < 3; ++axis) {
      const bool below = p(axis) < limits.workspace_min(axis);
      const bool above = p(axis) > limits.workspace_max(axis);
      eval.check(Watch::kWorkspace, below || above, p(axis),
                 below ? limits.workspace_min(axis) : limits.workspace_max(axis), axis);
    }
    auto keep_out = [&](const Vector3& point_to_check, int frame) {
      const double clearance = (point_to_check - limits.keep_out.point).dot(limits.keep_out.normal);
      eval.check(Watch::kKeepOut, clearance < limits.keep_out_margin_m, clearance,
                 limits.keep_out_margin_m, frame);
    };
    keep_out(p, model.tcp_frame);
    if (model.camera_frame >= 0) keep_out(camera_position, model.camera_frame);

    if (point != nullptr) {
      eval.check(Watch::kPenetration, point->signed_distance < -limits.penetration_max_m,
                 point->signed_distance, -limits.penetration_max_m);
      if (input.surface_mode) {
        const double deviation = std::acos(std::clamp(-probe_axis.dot(point->normal), -1.0, 1.0));
        eval.check(Watch::kOrientation, deviation > limits.orientation_max_rad, deviation,
                   limits.orientation_max_rad);
      }
    }
  }

  // Feedback consistency: over each window the position must move as its own velocity says.
  // A stuck encoder (the position frozen while the drive still reports motion, or a repeated
  // sample) leaves the integrated velocity unexplained; honest readings agree to the velocity
  // filter's lag and the encoder's resolution, far inside the tolerance.
  if (finite) {
    if (data.feedback_cycles == 0) data.feedback_q_start = input.q;
    data.feedback_integral += input.qdot * model.period_s;
    if (++data.feedback_cycles >= kFeedbackWindowCycles) {
      for (int i = 0; i < model::kDof; ++i) {
        const double moved = input.q(i) - data.feedback_q_start(i);
        const double expected = data.feedback_integral(i);
        const double tolerance =
            kFeedbackToleranceRad + kFeedbackToleranceShare * std::abs(expected);
        const double mismatch = std::abs(moved - expected);
        eval.check(Watch::kJointFeedback, mismatch > tolerance, mismatch, tolerance, i);
      }
      data.feedback_cycles = 0;
      data.feedback_integral.setZero();
    }
  }

  const board::InputAges& ages = limits.input_age_s;
  auto age = [&](Watch watch, double stamp, double limit) {
    const double value = input.time_s - stamp;
    eval.check(watch, !(value <= limit), value, limit);
  };
  const double newest_joint_s = std::max(input.stamps.joints_s, input.stamps.joints_newest_s);
  age(Watch::kJointsAge, newest_joint_s, ages.joints);
  if (input.time_s - newest_joint_s <= ages.joints) {
    age(Watch::kJointLost, input.stamps.joints_s, ages.joints);
  }
  // An input never received (stamp 0) is as old as the monitor: a sensor that never answers
  // trips too, one age limit after the monitor's first cycle.
  const auto since_start = [&](double stamp) { return stamp > 0.0 ? stamp : data.start_time_s; };
  if (input.ft_expected || input.ft_valid)
    age(Watch::kFtAge, since_start(input.stamps.ft_s), ages.ft);
  // The surface and the operator's supervision matter while the probe is driven on the surface:
  // a hold or a gravity mode needs neither a fresh mesh nor a live client.
  if (input.surface_mode) {
    age(Watch::kMeshAge, since_start(input.stamps.mesh_s), ages.mesh);
    age(Watch::kCommandAge, since_start(input.stamps.command_s), ages.command);
  }
  data.consecutive_overruns = input.overrun ? data.consecutive_overruns + 1 : 0;
  eval.check(Watch::kOverrun, data.consecutive_overruns > limits.overrun_cycles_max,
             data.consecutive_overruns, limits.overrun_cycles_max);
  data.active = now_active;

  // Latch: the state only escalates until an explicit reset.
  if (eval.escalation > data.state) {
    const SafetyState previous_state = data.state;
    data.state = eval.escalation;
    data.cause = eval.escalation_cause;
    if (data.state == SafetyState::kStop1) data.stop1_start_s = input.time_s;
    if (data.state == SafetyState::kRetreat || previous_state == SafetyState::kNormal) {
      // Retreat along the surface normal (or back along the probe axis without a surface).
      const Vector3 away =
          point != nullptr ? point->normal : Vector3(-data.tcp_pose.rotation.col(2));
      data.retreat_target = data.tcp_pose.translation + limits.retreat_distance_m * away;
      data.retreat_rotation = data.tcp_pose.rotation;
    }
  }

  const JointVector& torque_max = limits.joints.torque_max;
  const double max_step = limits.joints.torque_rate_max_nm_per_s * model.period_s;
  JointVector tau = JointVector::Zero();
  bool enabled = true;
  switch (data.state) {
    case SafetyState::kNormal:
      tau = input.tau_command;
      break;
    case SafetyState::kRetreat: {
      // A spring to the target whose pull is capped at retreat_speed: the reflex must not trip
      // the probe-speed watch on its own way out (an uncapped 10 mm step peaks near 0.07 m/s).
      Vector3 velocity_wanted = (model.retreat_stiffness / model.retreat_damping) *
                                (data.retreat_target - data.tcp_pose.translation);
      const double speed_wanted = velocity_wanted.norm();
      if (speed_wanted > model.retreat_speed_m_s) {
        velocity_wanted *= model.retreat_speed_m_s / speed_wanted;
      }
      const Vector3 force = model.retreat_damping * (velocity_wanted - tcp_velocity);
      const Eigen::AngleAxisd turn(data.retreat_rotation * data.tcp_pose.rotation.transpose());
      const Vector3 moment = model.retreat_rot_stiffness * turn.angle() * turn.axis() -
                             model.retreat_rot_damping * tcp_angular;
      tau = data.gravity_torque - model.joint_damping.cwiseProduct(input.qdot);
      tau.noalias() += data.tcp_jacobian.topRows<3>().transpose() * force;
      tau.noalias() += data.tcp_jacobian.bottomRows<3>().transpose() * moment;
      break;
    }
    case SafetyState::kStop1:
      if (input.time_s - data.stop1_start_s < limits.stop1_duration_s) {
        tau = data.gravity_torque - model.joint_damping.cwiseProduct(input.qdot);
      } else {
        enabled = false;
      }
      break;
    case SafetyState::kStop0:
      enabled = false;
      break;
  }
  if (!finite && data.state != SafetyState::kStop0) enabled = false;  // cannot compute a torque
  bool clamped = false;
  if (enabled) {
    // Overriding torques ramp at the board's rate from what was sent last, like the controller's.
    if (data.state != SafetyState::kNormal && data.has_previous) {
      tau = tau.array()
                .max(data.tau_previous.array() - max_step)
                .min(data.tau_previous.array() + max_step)
                .matrix();
    }
    const JointVector limited = clampToLimits(tau, torque_max);
    clamped = limited != tau;
    tau = limited;
  } else {
    tau.setZero();
  }
  if (!tau.allFinite()) {
    tau.setZero();
    enabled = false;
  }
  data.tau_previous = tau;
  data.has_previous = true;
  output.tau = tau;
  output.torque_enabled = enabled;
  output.state = data.state;
  output.warning = eval.warning;
  output.clamped = clamped;
  output.normal_force = normal_force;
  return data.state;
}

}  // namespace ius::safety
