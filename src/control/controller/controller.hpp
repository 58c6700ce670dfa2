#pragma once
// The impedance controller of the RT loop: an immutable ControllerModel (from the board, at
// start-up), a preallocated ControllerData, and controllerStep(), which allocates nothing.
//
// One cycle:
//   updateKinematics(model, data, q);              // FK, TCP pose and Jacobian, g, M = L L^T
//   closestPoint(surface, scratch, data.tcp_pose.translation, point);   // the caller's query
//   controllerStep(model, data, input, output);     // rho, J_rho, the law, the torque limits
// controllerStep recomputes the kinematics itself when they were computed for another q.
#include <cstdint>
#include <stdexcept>

#include "board/board.hpp"
#include "control/controller/controller_types.hpp"
#include "control/controller/impedance_damping.hpp"
#include "control/controller/surface_coordinates.hpp"
#include "control/controller/task_impedance.hpp"
#include "control/controller/task_inertia.hpp"
#include "control/model/mass_factor_solve.hpp"
#include "control/model/model.hpp"
#include "control/surface/surface_point.hpp"

namespace ius::controller {

struct ControllerConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class ControlMode : std::uint8_t {
  kGravityCompensation,  // tau = g(q) - D_gc qdot
  kJointImpedance,       // tau = K_q (q_d - q) + D_q (qdot_d - qdot) + g(q)
  kSurfaceImpedance,     // tau = J_rho^T [K (rho_d - rho) + D (rhodot_d - rhodot)] + g + N tau_0
};
// Both impedance modes add the friction feed-forward (ControllerModel::friction_compensation).

struct ControllerModel {
  model::Model robot;
  model::FrameIndex tcp_frame = -1;
  double period_s = 0.001;
  // Surface impedance: diagonal K over rho = (s1, s2, d, eps), D from double diagonalisation.
  Vector6 surface_stiffness = Vector6::Zero();
  double surface_damping_ratio = 0.7;
  // Joint impedance: diagonal K_q, D_q from double diagonalisation with M.
  JointVector joint_stiffness = JointVector::Zero();
  double joint_damping_ratio = 0.7;
  // Null-space posture torque tau_0 = k (q_posture - q) - d qdot, projected dynamically
  // consistently.
  double nullspace_stiffness = 0.0;
  double nullspace_damping = 0.0;
  JointVector posture = JointVector::Zero();
  JointVector gravity_comp_damping = JointVector::Zero();
  // Identified joint friction fed forward in the impedance modes, on the joint velocity the
  // setpoint asks for (not the measured one: that would be negative damping where the arm has
  // less friction than the model).
  board::FrictionCompensation friction_compensation;
  JointVector friction_at_rest = JointVector::Zero();  // gazFrictionAtRest of its model
  JointVector torque_max = JointVector::Zero();
  double torque_rate_max_nm_per_s = 1000.0;
  // Near singularities: with every surface stiffness > 0, the squared modal frequencies (the
  // eigenvalues of K^1/2 J M^-1 J^T K^1/2) are floored at mobility_floor * min(K); otherwise the
  // eigenvalues of J M^-1 J^T at mobility_floor. Either way Lambda_rho and D stay bounded.
  double mobility_floor = 1.0e-3;
  // Which J maps the task force to torques (and defines Lambda_rho and the null space).
  //  kExact: the exact J_rho. R_d depends on where the probe is, so the orientation potential
  //    K_eps eps^2 / 2 also pulls the probe *along* the surface, by K_eps eps times the curvature
  //    of the normal field: on the dome's gyri (curvature ~100 1/m) a 1 deg error pushes ~0.5 N
  //    sideways, and that term's piecewise-linear derivative jumps at every triangle edge.
  //  kDecoupled (default): the eps rows map the probe's own angular velocity only, so the
  //    orientation stiffness turns the probe and nothing else; the surface's turning under the
  //    moving probe stays in rhodot (exact J), where the damping acts on the relative rate.
  board::OrientationJacobian orientation_jacobian = board::OrientationJacobian::kDecoupled;
  // kDecoupled: the surface's turning rate under the probe, omega_d = W_d pdot, is piecewise
  // constant over the mesh's faces (W_d comes from the interpolated normals). The eps damping
  // tracks it through a first-order low-pass with this time constant, so that crossing a
  // triangle edge ramps the damping torque instead of stepping it. 0 disables the filter.
  double turn_rate_filter_s = 0.02;
};

// From the board (gains, torque limits, rate) and the robot model. The TCP frame is "probe_tcp".
// Throws ControllerConfigError naming the field and the value when a value is unusable.
ControllerModel makeControllerModel(const board::Board& board, const model::Model& robot);
// Checks a model built or edited by hand; throws ControllerConfigError like the above.
void validateControllerModel(const ControllerModel& model);

struct SurfaceSetpoint {
  Vector3 position = Vector3::Zero();  // (s1_d, s2_d, d_d) in m
  Vector3 velocity = Vector3::Zero();  // their rates, m/s
  double psi = 0.0;                    // commanded rotation about the normal (rad)
  // eps_d: the orientation error left to the probe (the vector part of R_d^T R, as rho's eps).
  // 0 is aligned with the surface; ControlCore leads it in from the probe's own at the start of
  // a surface mode, so the switch is no step in torque.
  Vector3 eps = Vector3::Zero();
};

struct JointSetpoint {
  JointVector position = JointVector::Zero();
  JointVector velocity = JointVector::Zero();
};

struct ControllerInput {
  ControlMode mode = ControlMode::kGravityCompensation;
  JointVector q = JointVector::Zero();
  JointVector qdot = JointVector::Zero();
  // The surface query at data.tcp_pose.translation; needed in kSurfaceImpedance only.
  const surface::SurfacePoint* surface_point = nullptr;
  SurfaceSetpoint surface;
  JointSetpoint joint;
};

enum class StepStatus : std::uint8_t {
  kOk,
  kNoSurfacePoint,   // surface mode without a valid point: gravity compensation was applied
  kMassNotPositive,  // M(q) did not factorise: gravity compensation was applied
  kNonFiniteInput,   // q or qdot not finite: torque held at the previous command
  kNonFiniteTorque,  // the law produced NaN/Inf: torque held at the previous command
};

const char* toString(StepStatus status);

struct ControllerOutput {
  JointVector tau = JointVector::Zero();            // after rate limit and saturation
  JointVector tau_unlimited = JointVector::Zero();  // the law's torque before the limits
  ControlMode mode_applied = ControlMode::kGravityCompensation;
  StepStatus status = StepStatus::kOk;
  bool rate_limited = false;
  bool saturated = false;
  int singular_directions = 0;  // eigenvalues of J M^-1 J^T raised to the floor
};

struct ControllerData {
  model::Data robot;
  bool kinematics_valid = false;
  bool mass_ok = false;
  model::Transform tcp_pose;
  model::Jacobian tcp_jacobian = model::Jacobian::Zero();

  SurfaceCoordinates coordinates;
  Vector6 rho_dot = Vector6::Zero();
  Vector3 turn_rate_filtered = Vector3::Zero();  // omega_d after the low-pass (kDecoupled)
  bool turn_rate_valid = false;                  // false: the next surface cycle restarts it
  Vector6 task_force = Vector6::Zero();          // K (rho_d - rho) + D (rhodot_d - rhodot)
  Matrix6 task_stiffness = Matrix6::Zero();
  // Lambda_rho (regularised) and D_rho of the two-solver path (a zero surface stiffness); with
  // every stiffness > 0 they stay factored in task_impedance_solver (matrices() forms them).
  Matrix6 task_inertia = Matrix6::Zero();
  Matrix6 task_damping = Matrix6::Zero();
  JointMatrix joint_stiffness = JointMatrix::Zero();
  JointMatrix joint_damping = JointMatrix::Zero();
  // J M^-1 J^T = X^T X with X = L^-1 J^T (M = L L^T): symmetric by construction, and M^-1 J^T =
  // L^-T X serves the projector and the desired joint velocity without forming M^-1.
  model::JointRows<kTaskDim> whitened_jt = model::JointRows<kTaskDim>::Zero();  // X
  model::JointRows<kTaskDim> minv_jt = model::JointRows<kTaskDim>::Zero();      // M^-1 J^T
  Matrix6 mobility = Matrix6::Zero();                                           // J M^-1 J^T
  JointVector tau_task = JointVector::Zero();
  JointVector tau_nullspace = JointVector::Zero();
  JointVector tau_friction = JointVector::Zero();  // the feed-forward added this cycle
  JointVector qdot_desired = JointVector::Zero();  // from the setpoint; drives tau_friction
  JointVector tau_previous = JointVector::Zero();
  bool has_previous = false;

  TaskImpedance task_impedance_solver;  // Lambda and D together (all surface stiffnesses > 0)
  TaskInertia task_inertia_solver;
  DoubleDiagonalisation<kTaskDim> task_damping_solver;
  DoubleDiagonalisation<kDof> joint_damping_solver;
};

// Sets up data for the model (diagonal stiffness matrices). Start-up only.
void initControllerData(const ControllerModel& model, ControllerData& data);

// FK, TCP pose and Jacobian, g, M and its Cholesky factor for q.
void updateKinematics(const ControllerModel& model, ControllerData& data, const JointVector& q);

// The law for one cycle. Never allocates or throws.
StepStatus controllerStep(const ControllerModel& model, ControllerData& data,
                          const ControllerInput& input, ControllerOutput& output);

// The torque actually sent (e.g. after the safety monitor overrode it): the next cycle's rate
// limit starts from it. Without a call the limit starts from the controller's own last output.
void noteAppliedTorque(ControllerData& data, const JointVector& tau_applied);

}  // namespace ius::controller
