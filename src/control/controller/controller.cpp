#include "control/controller/controller.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "control/controller/torque_limits.hpp"
#include "control/model/joint_friction.hpp"

namespace ius::controller {
namespace {

[[noreturn]] void reject(const std::string& field, double value, const std::string& expected) {
  std::ostringstream message;
  message << "controller model: " << field << " = " << value << ", expected " << expected;
  throw ControllerConfigError(message.str());
}

void requireNonNegative(const std::string& field, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) reject(field, value, "a finite value >= 0");
}

void requirePositive(const std::string& field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) reject(field, value, "a finite value > 0");
}

void gravityCompensation(const ControllerModel& model, const ControllerData& data,
                         const JointVector& qdot, JointVector& tau) {
  tau = data.robot.gravity_torque - model.gravity_comp_damping.cwiseProduct(qdot);
}

}  // namespace

const char* toString(StepStatus status) {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kNoSurfacePoint:
      return "no valid surface point: gravity compensation applied";
    case StepStatus::kMassNotPositive:
      return "mass matrix not positive definite: gravity compensation applied";
    case StepStatus::kNonFiniteInput:
      return "q or qdot not finite: previous torque held";
    case StepStatus::kNonFiniteTorque:
      return "torque not finite: previous torque held";
  }
  return "unknown";
}

void validateControllerModel(const ControllerModel& model) {
  if (model.tcp_frame < 0 || model.tcp_frame >= model.robot.frame_count) {
    reject("tcp_frame", model.tcp_frame, "a frame of the robot model (probe_tcp)");
  }
  requirePositive("period_s", model.period_s);
  for (int i = 0; i < kTaskDim; ++i) {
    requireNonNegative("gains.surface.stiffness[" + std::to_string(i) + "]",
                       model.surface_stiffness(i));
  }
  requirePositive("gains.surface.damping_ratio", model.surface_damping_ratio);
  requirePositive("gains.joint.damping_ratio", model.joint_damping_ratio);
  for (int i = 0; i < kDof; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    requireNonNegative("gains.joint.stiffness" + index, model.joint_stiffness(i));
    requireNonNegative("gains.gravity_comp_damping" + index, model.gravity_comp_damping(i));
    requirePositive("limits.joints.torque_max" + index, model.torque_max(i));
    if (!std::isfinite(model.posture(i)))
      reject("gains.nullspace.posture" + index, model.posture(i), "finite");
  }
  requireNonNegative("gains.nullspace.stiffness", model.nullspace_stiffness);
  requireNonNegative("gains.nullspace.damping", model.nullspace_damping);
  requirePositive("limits.joints.torque_rate_max_nm_per_s", model.torque_rate_max_nm_per_s);
  requirePositive("mobility_floor", model.mobility_floor);
  requireNonNegative("turn_rate_filter_s", model.turn_rate_filter_s);
  const double fraction = model.friction_compensation.fraction;
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    reject("gains.friction_compensation.fraction", fraction, "a value in [0, 1]");
  }
}

ControllerModel makeControllerModel(const board::Board& board, const model::Model& robot) {
  ControllerModel model;
  model.robot = robot;
  model.tcp_frame = model::frameIndex(robot, "probe_tcp");
  requirePositive("control.rate_hz", board.control.rate_hz);
  model.period_s = 1.0 / board.control.rate_hz;
  model.surface_stiffness = board.gains.surface.stiffness;
  model.surface_damping_ratio = board.gains.surface.damping_ratio;
  model.joint_stiffness = board.gains.joint.stiffness;
  model.joint_damping_ratio = board.gains.joint.damping_ratio;
  model.nullspace_stiffness = board.gains.nullspace.stiffness;
  model.nullspace_damping = board.gains.nullspace.damping;
  model.posture = board.gains.nullspace.posture;
  model.gravity_comp_damping = board.gains.gravity_comp_damping;
  model.friction_compensation = board.gains.friction_compensation;
  model.friction_at_rest = model::gazFrictionAtRest(model.friction_compensation.model);
  model.torque_max = board.limits.joints.torque_max;
  model.torque_rate_max_nm_per_s = board.limits.joints.torque_rate_max_nm_per_s;
  model.orientation_jacobian = board.gains.surface.orientation_jacobian;
  validateControllerModel(model);
  return model;
}

void initControllerData(const ControllerModel& model, ControllerData& data) {
  data.kinematics_valid = false;
  data.has_previous = false;
  data.turn_rate_valid = false;
  data.task_stiffness = model.surface_stiffness.asDiagonal();
  data.joint_stiffness = model.joint_stiffness.asDiagonal();
}

void updateKinematics(const ControllerModel& model, ControllerData& data, const JointVector& q) {
  model::forwardKinematics(model.robot, data.robot, q);
  data.tcp_pose = model::framePose(model.robot, data.robot, model.tcp_frame);
  model::frameJacobian(model.robot, data.robot, model.tcp_frame, data.tcp_jacobian);
  model::computeGravity(model.robot, data.robot);
  model::computeMassMatrix(model.robot, data.robot);
  data.mass_ok = model::factorizeMassMatrix(data.robot);
  data.kinematics_valid = true;
}

StepStatus controllerStep(const ControllerModel& model, ControllerData& data,
                          const ControllerInput& input, ControllerOutput& output) {
  const double max_step = model.torque_rate_max_nm_per_s * model.period_s;
  const JointVector* previous = data.has_previous ? &data.tau_previous : nullptr;
  auto finish = [&](StepStatus status, ControlMode applied) {
    const TorqueLimitResult limited = limitTorque(model.torque_max, max_step, previous, output.tau);
    output.rate_limited = limited.rate_limited;
    output.saturated = limited.saturated;
    output.mode_applied = applied;
    output.status = status;
    data.tau_previous = output.tau;
    data.has_previous = true;
    return status;
  };
  auto hold = [&](StepStatus status) {
    output.tau = data.has_previous ? data.tau_previous : JointVector::Zero();
    output.tau_unlimited = output.tau;
    return finish(status, ControlMode::kGravityCompensation);
  };

  if (!input.q.allFinite() || !input.qdot.allFinite()) return hold(StepStatus::kNonFiniteInput);
  if (!data.kinematics_valid || data.robot.q != input.q) updateKinematics(model, data, input.q);
  output.singular_directions = 0;

  ControlMode applied = input.mode;
  StepStatus status = StepStatus::kOk;
  JointVector& tau = output.tau;
  const bool exact_eps_rows = model.orientation_jacobian == board::OrientationJacobian::kExact;
  if (!data.mass_ok && applied != ControlMode::kGravityCompensation) {
    applied = ControlMode::kGravityCompensation;
    status = StepStatus::kMassNotPositive;
  }
  if (applied == ControlMode::kSurfaceImpedance) {
    const bool ok =
        input.surface_point != nullptr &&
        computeSurfaceCoordinates(data.tcp_pose, data.tcp_jacobian, *input.surface_point,
                                  input.surface.psi, data.coordinates, exact_eps_rows);
    if (!ok) {
      applied = ControlMode::kGravityCompensation;
      status = StepStatus::kNoSurfacePoint;
    }
  }

  if (applied != ControlMode::kSurfaceImpedance) data.turn_rate_valid = false;
  switch (applied) {
    case ControlMode::kGravityCompensation:
      gravityCompensation(model, data, input.qdot, tau);
      break;
    case ControlMode::kJointImpedance: {
      if (!data.joint_damping_solver.compute(data.joint_stiffness, data.robot.mass,
                                             model.joint_damping_ratio, data.joint_damping)) {
        gravityCompensation(model, data, input.qdot, tau);
        status = StepStatus::kMassNotPositive;
        applied = ControlMode::kGravityCompensation;
        break;
      }
      data.qdot_desired = input.joint.velocity;
      tau.noalias() = data.joint_stiffness * (input.joint.position - input.q);
      tau.noalias() += data.joint_damping * (input.joint.velocity - input.qdot);
      tau += data.robot.gravity_torque;
      break;
    }
    case ControlMode::kSurfaceImpedance: {
      const TaskJacobian& j =
          exact_eps_rows ? data.coordinates.jacobian : data.coordinates.jacobian_decoupled;
      data.whitened_jt = j.transpose();
      model::solveMassLowerInPlace(data.robot, data.whitened_jt);
      data.mobility.setZero();  // X^T X as a sum of outer products of X's rows (vectorised)
      for (int i = 0; i < kDof; ++i) {
        data.mobility.noalias() += data.whitened_jt.row(i).transpose() * data.whitened_jt.row(i);
      }
      data.minv_jt = data.whitened_jt;
      model::solveMassUpperInPlace(data.robot, data.minv_jt);
      // Every stiffness > 0: Lambda and D stay factored and are applied to vectors.
      const bool factored = model.surface_stiffness.minCoeff() > 0.0;
      if (factored) {
        output.singular_directions =
            data.task_impedance_solver.update(data.mobility, model.surface_stiffness,
                                              model.surface_damping_ratio, model.mobility_floor);
      } else {
        // A direction without stiffness has no modal frequency: two solvers instead of one.
        output.singular_directions = data.task_inertia_solver.compute(
            data.mobility, model.mobility_floor, data.task_inertia);
        if (!data.task_damping_solver.compute(data.task_stiffness, data.task_inertia,
                                              model.surface_damping_ratio, data.task_damping)) {
          data.task_damping.setZero();
        }
      }
      const Vector3 tcp_velocity = data.tcp_jacobian.topRows<3>() * input.qdot;
      const Vector3 omega = data.tcp_jacobian.bottomRows<3>() * input.qdot;
      data.rho_dot = surfaceRate(data.coordinates, *input.surface_point, tcp_velocity, omega);
      Vector6 error;
      error.head<3>() = input.surface.position - data.coordinates.rho.head<3>();
      error.tail<3>() = input.surface.eps - data.coordinates.rho.tail<3>();
      Vector6 rate_error;
      rate_error.head<3>() = input.surface.velocity - data.rho_dot.head<3>();
      if (exact_eps_rows) {
        rate_error.tail<3>() = -data.rho_dot.tail<3>();
      } else {
        const Vector3 turn_rate = data.coordinates.desired_rotation_rate * tcp_velocity;
        const double alpha = model.period_s / (model.turn_rate_filter_s + model.period_s);
        if (data.turn_rate_valid) {
          data.turn_rate_filtered += alpha * (turn_rate - data.turn_rate_filtered);
        } else {
          data.turn_rate_filtered = turn_rate;
          data.turn_rate_valid = true;
        }
        rate_error.tail<3>() = -data.coordinates.eps_rate * (omega - data.turn_rate_filtered);
      }
      auto inertiaTimes = [&](const Vector6& x) -> Vector6 {
        return factored ? data.task_impedance_solver.applyInertia(x) : data.task_inertia * x;
      };
      auto dampingTimes = [&](const Vector6& x) -> Vector6 {
        return factored ? data.task_impedance_solver.applyDamping(x) : data.task_damping * x;
      };
      data.task_force = model.surface_stiffness.cwiseProduct(error) + dampingTimes(rate_error);
      data.tau_task.noalias() = j.transpose() * data.task_force;
      // The joint motion the setpoint asks for (dynamically consistent inverse of J): it drives
      // the friction feed-forward, which on the measured velocity would be negative damping.
      Vector6 task_rate_desired = Vector6::Zero();
      task_rate_desired.head<3>() = input.surface.velocity;
      // Decoupled eps rows see the probe's own rotation: following the surface is a rotation
      // at the surface's turning rate.
      if (!exact_eps_rows) {
        task_rate_desired.tail<3>() = data.coordinates.eps_rate * data.turn_rate_filtered;
      }
      const Vector6 task_momentum_desired = inertiaTimes(task_rate_desired);
      data.qdot_desired.noalias() = data.minv_jt * task_momentum_desired;

      // N tau_0 = tau_0 - J^T Lambda J M^-1 tau_0: the posture torque does not disturb the task
      // dynamics. Applied as matrix-vector products, without forming N.
      const JointVector posture_torque = model.nullspace_stiffness * (model.posture - input.q) -
                                         model.nullspace_damping * input.qdot;
      const Vector6 task_acceleration_of_posture = data.minv_jt.transpose() * posture_torque;
      const Vector6 task_force_of_posture = inertiaTimes(task_acceleration_of_posture);
      data.tau_nullspace = posture_torque;
      data.tau_nullspace.noalias() -= j.transpose() * task_force_of_posture;
      tau = data.tau_task + data.tau_nullspace + data.robot.gravity_torque;
      break;
    }
  }
  data.tau_friction.setZero();
  if (applied != ControlMode::kGravityCompensation && model.friction_compensation.fraction > 0.0) {
    data.tau_friction = model.friction_compensation.fraction *
                        model::gazFrictionTorque(model.friction_compensation.model,
                                                 model.friction_at_rest, data.qdot_desired);
    tau += data.tau_friction;
  }
  output.tau_unlimited = tau;
  if (!tau.allFinite()) return hold(StepStatus::kNonFiniteTorque);
  return finish(status, applied);
}

void noteAppliedTorque(ControllerData& data, const JointVector& tau_applied) {
  data.tau_previous = tau_applied;
  data.has_previous = true;
}

}  // namespace ius::controller
