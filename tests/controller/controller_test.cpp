#include <cmath>

#include <catch2/catch.hpp>

#include "control/controller/controller.hpp"
#include "control/model/joint_friction.hpp"
#include "controller/analytic_surfaces.hpp"
#include "controller/test_robot.hpp"
#include "support/alloc_counter.hpp"

using namespace ius;
using namespace ius::controller;

namespace {

ControllerModel boardController() {
  return makeControllerModel(testing::simBoard(), testing::simModel());
}

// A plane `height` below the TCP at q, normal up, t1 = x.
testing::AnalyticPlane planeBelow(const ControllerModel& cm, const JointVector& q, double height) {
  ControllerData data;
  initControllerData(cm, data);
  updateKinematics(cm, data, q);
  testing::AnalyticPlane plane;
  plane.origin = data.tcp_pose.translation - Vector3(0, 0, height);
  return plane;
}

}  // namespace

TEST_CASE("the controller model comes from the board and rejects bad values by name") {
  ControllerModel cm = boardController();
  CHECK(cm.period_s == Approx(0.001));
  CHECK(cm.surface_stiffness == testing::simBoard().gains.surface.stiffness);
  CHECK(cm.torque_rate_max_nm_per_s == Approx(1000.0));
  cm.joint_stiffness(3) = -1.0;
  CHECK_THROWS_WITH(validateControllerModel(cm), Catch::Contains("gains.joint.stiffness[3]"));
  cm = boardController();
  cm.torque_max(6) = 0.0;
  CHECK_THROWS_WITH(validateControllerModel(cm), Catch::Contains("torque_max[6]"));
}

TEST_CASE("gravity compensation and joint impedance give their textbook torques") {
  const ControllerModel cm = boardController();
  ControllerData data;
  initControllerData(cm, data);
  ControllerInput input;
  input.q = testing::homePosture();
  input.qdot << 0.1, -0.2, 0.05, 0.1, -0.1, 0.2, 0.3;
  ControllerOutput out;
  input.mode = ControlMode::kGravityCompensation;
  REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
  model::Data reference;
  model::forwardKinematics(cm.robot, reference, input.q);
  const JointVector g = model::computeGravity(cm.robot, reference);
  CHECK(out.tau_unlimited.isApprox(g - cm.gravity_comp_damping.cwiseProduct(input.qdot), 1e-12));

  // Joint impedance at rest on the setpoint: exactly g; off it: the spring torque on top.
  input.mode = ControlMode::kJointImpedance;
  input.qdot.setZero();
  input.joint.position = input.q;
  REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
  CHECK(out.tau_unlimited.isApprox(g, 1e-12));
  input.joint.position(1) += 0.001;
  REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
  JointVector expected = g;
  expected(1) += cm.joint_stiffness(1) * 0.001;
  CHECK(out.tau_unlimited.isApprox(expected, 1e-12));
}

TEST_CASE("surface impedance: at the setpoint and at rest only gravity remains") {
  const ControllerModel cm = boardController();
  ControllerData data;
  initControllerData(cm, data);
  ControllerInput input;
  input.mode = ControlMode::kSurfaceImpedance;
  input.q = cm.posture;  // so the posture torque is zero too
  const testing::AnalyticPlane plane = planeBelow(cm, input.q, 0.02);
  updateKinematics(cm, data, input.q);
  const surface::SurfacePoint point = plane.query(data.tcp_pose.translation);
  input.surface_point = &point;
  // The probe hangs straight down; take psi so that the measured yaw is the commanded one.
  const Matrix3 r = data.tcp_pose.rotation;
  input.surface.psi = std::atan2(-r(1, 0), r(0, 0));
  input.surface.position << point.s, point.signed_distance;
  ControllerOutput out;
  REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
  CHECK(data.coordinates.rho.tail<3>().norm() < 1e-6);
  model::Data reference;
  model::forwardKinematics(cm.robot, reference, input.q);
  CHECK((out.tau_unlimited - model::computeGravity(cm.robot, reference)).norm() < 1e-4);

  // Commanding 1 mm deeper pulls the probe down with K_d * 1 mm along the normal.
  input.surface.position(2) -= 0.001;
  REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
  CHECK(data.task_force(2) == Approx(-cm.surface_stiffness(2) * 0.001).epsilon(1e-3));
}

TEST_CASE("the null-space torque causes no task-space acceleration (dynamic consistency)") {
  const ControllerModel cm = boardController();
  ControllerData data;
  initControllerData(cm, data);
  ControllerInput input;
  input.mode = ControlMode::kSurfaceImpedance;
  input.q = cm.posture;
  input.q(0) += 0.3;
  input.q(2) -= 0.4;  // far from the posture: a large posture torque
  input.qdot << 0.1, 0.2, -0.1, 0.1, 0.2, -0.3, 0.1;
  testing::AnalyticSphere sphere;
  updateKinematics(cm, data, input.q);
  sphere.centre = data.tcp_pose.translation + Vector3(0.02, -0.01, -0.15);
  sphere.radius = 0.12;
  const surface::SurfacePoint point = sphere.query(data.tcp_pose.translation);
  input.surface_point = &point;
  ControllerOutput out;
  REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
  REQUIRE(data.tau_nullspace.norm() > 0.1);
  const JointVector joint_acceleration = model::solveMass(data.robot, data.tau_nullspace);
  // The decoupled rows span the exact J's row space: the same null space.
  const Vector6 task_acceleration = data.coordinates.jacobian_decoupled * joint_acceleration;
  CHECK(task_acceleration.norm() < 1e-9 * joint_acceleration.norm() + 1e-12);
}

TEST_CASE("near and at singular configurations the torques stay finite and bounded") {
  const ControllerModel cm = boardController();
  double largest = 0.0;
  int floored_at_singularity = 0;
  for (double offset : {0.3, 1e-2, 1e-4, 1e-7, 0.0}) {
    ControllerData data;
    initControllerData(cm, data);
    ControllerInput input;
    input.mode = ControlMode::kSurfaceImpedance;
    input.q.setZero();  // stretched upright: elbow and wrist axes aligned
    input.q(3) = -offset;
    input.q(5) = offset;
    input.qdot.setConstant(0.2);
    updateKinematics(cm, data, input.q);
    testing::AnalyticPlane plane;  // above the arm, normal down: the probe points up into it
    plane.origin = data.tcp_pose.translation + Vector3(0, 0, 0.02);
    plane.frame.col(1) = -plane.frame.col(1);
    plane.frame.col(2) = -plane.frame.col(2);
    const surface::SurfacePoint point = plane.query(data.tcp_pose.translation);
    input.surface_point = &point;
    input.surface.position << point.s.x() + 0.01, point.s.y() - 0.01, 0.0;
    input.surface.psi = 0.3;
    ControllerOutput out;
    REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
    INFO("offset " << offset << " tau " << out.tau_unlimited.transpose());
    REQUIRE(out.tau_unlimited.allFinite());
    Matrix6 inertia, damping;
    data.task_impedance_solver.matrices(inertia, damping);
    CHECK(inertia.allFinite());
    CHECK(damping.allFinite());
    largest = std::max(largest, out.tau_unlimited.cwiseAbs().maxCoeff());
    if (offset == 0.0) floored_at_singularity = out.singular_directions;
  }
  CHECK(floored_at_singularity > 0);
  CHECK(largest < 200.0);
}

TEST_CASE("torque rate limit and saturation hold, and the step allocates nothing") {
  const ControllerModel cm = boardController();
  ControllerData data;
  initControllerData(cm, data);
  ControllerInput input;
  input.mode = ControlMode::kJointImpedance;
  input.q = testing::homePosture();
  input.joint.position = input.q;
  ControllerOutput out;
  REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
  const JointVector first = out.tau;
  input.joint.position(0) += 1.0;  // 600 Nm demanded on joint 0
  input.joint.position(6) += 1.0;  // 50 Nm on joint 6, limit 12
  const double max_step = cm.torque_rate_max_nm_per_s * cm.period_s;
  JointVector previous = first;
  std::size_t allocations = 0;
  for (int cycle = 0; cycle < 200; ++cycle) {
    allocations += testing::countAllocations([&] { controllerStep(cm, data, input, out); });
    CHECK((out.tau - previous).cwiseAbs().maxCoeff() <= max_step + 1e-12);
    CHECK((out.tau.cwiseAbs() - cm.torque_max).maxCoeff() <= 1e-12);
    previous = out.tau;
  }
  CHECK(out.saturated);
  CHECK(out.tau(0) == Approx(cm.torque_max(0)));
  CHECK(out.tau(6) == Approx(cm.torque_max(6)));
  CHECK(allocations == 0);

  // The surface mode on a sphere is allocation-free too.
  input.mode = ControlMode::kSurfaceImpedance;
  testing::AnalyticSphere sphere;
  sphere.centre = data.tcp_pose.translation - Vector3(0, 0, 0.15);
  const surface::SurfacePoint point = sphere.query(data.tcp_pose.translation);
  input.surface_point = &point;
  allocations = testing::countAllocations([&] { controllerStep(cm, data, input, out); });
  CHECK(out.status == StepStatus::kOk);
  CHECK(allocations == 0);
}

TEST_CASE("bad inputs fall back safely with a status") {
  const ControllerModel cm = boardController();
  ControllerData data;
  initControllerData(cm, data);
  ControllerInput input;
  input.mode = ControlMode::kSurfaceImpedance;
  input.q = testing::homePosture();
  ControllerOutput out;
  CHECK(controllerStep(cm, data, input, out) == StepStatus::kNoSurfacePoint);
  CHECK(out.mode_applied == ControlMode::kGravityCompensation);
  CHECK(out.tau.isApprox(data.robot.gravity_torque, 1e-12));
  const JointVector held = out.tau;
  input.qdot(2) = std::nan("");
  CHECK(controllerStep(cm, data, input, out) == StepStatus::kNonFiniteInput);
  CHECK(out.tau == held);
}

TEST_CASE("closed loop on the own rigid-body model: the probe settles on rho_d on a plane") {
  const ControllerModel cm = boardController();
  ControllerData data;
  initControllerData(cm, data);
  JointVector q = cm.posture;
  q(0) += 0.1;
  JointVector qdot = JointVector::Zero();
  const testing::AnalyticPlane plane = planeBelow(cm, q, 0.03);
  updateKinematics(cm, data, q);
  const surface::SurfacePoint start = plane.query(data.tcp_pose.translation);
  ControllerInput input;
  input.mode = ControlMode::kSurfaceImpedance;
  input.surface.position << start.s.x() + 0.02, start.s.y() - 0.01, 0.01;
  input.surface.psi = 0.2;
  model::Data plant;
  const double dt = cm.period_s;
  surface::SurfacePoint point;
  for (int step = 0; step < 3000; ++step) {
    input.q = q;
    input.qdot = qdot;
    updateKinematics(cm, data, q);
    point = plane.query(data.tcp_pose.translation);
    input.surface_point = &point;
    ControllerOutput out;
    REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
    model::forwardKinematics(cm.robot, plant, q);
    const JointVector bias =
        model::computeCoriolis(cm.robot, plant, qdot) + model::computeGravity(cm.robot, plant);
    model::computeMassMatrix(cm.robot, plant);
    REQUIRE(model::factorizeMassMatrix(plant));
    const JointVector qddot = model::solveMass(plant, out.tau - bias);
    qdot += dt * qddot;
    q += dt * qdot;
  }
  INFO("rho " << data.coordinates.rho.transpose());
  CHECK(std::abs(data.coordinates.rho(0) - input.surface.position(0)) < 1e-4);
  CHECK(std::abs(data.coordinates.rho(1) - input.surface.position(1)) < 1e-4);
  CHECK(std::abs(data.coordinates.rho(2) - input.surface.position(2)) < 1e-4);
  CHECK(data.coordinates.rho.tail<3>().norm() < 1e-3);
  CHECK(qdot.norm() < 1e-2);
}

TEST_CASE("friction feed-forward follows the setpoint's motion, never the measured velocity") {
  const ControllerModel cm = boardController();
  REQUIRE(cm.friction_compensation.fraction > 0.0);
  ControllerData data;
  initControllerData(cm, data);
  ControllerInput input;
  input.mode = ControlMode::kSurfaceImpedance;
  input.q = cm.posture;
  const testing::AnalyticPlane plane = planeBelow(cm, input.q, 0.02);
  updateKinematics(cm, data, input.q);
  const surface::SurfacePoint point = plane.query(data.tcp_pose.translation);
  input.surface_point = &point;
  input.surface.position << point.s, point.signed_distance;
  // The arm moving while the setpoint rests: no feed-forward (it would be negative damping).
  input.qdot = JointVector::Constant(0.2);
  ControllerOutput out;
  REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
  CHECK(data.tau_friction.norm() == 0.0);
  // The setpoint moving along s1 at 10 mm/s with the arm at rest: the joints it asks for move
  // the probe that way, and the feed-forward is the model's friction at those velocities.
  input.qdot.setZero();
  input.surface.velocity = Vector3(0.01, 0.0, 0.0);
  REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
  const Vector6 task_rate = data.coordinates.jacobian_decoupled * data.qdot_desired;
  CHECK(task_rate(0) == Approx(0.01).epsilon(1e-6));
  CHECK(task_rate.segment<2>(1).norm() < 1e-9);
  const JointVector expected =
      cm.friction_compensation.fraction *
      model::gazFrictionTorque(cm.friction_compensation.model, data.qdot_desired);
  CHECK((data.tau_friction - expected).norm() < 1e-12);
  CHECK(data.tau_friction.norm() > 0.0);
}

TEST_CASE("the decoupled eps rows map the probe's own angular velocity, the exact J is kept") {
  const ControllerModel cm = boardController();
  REQUIRE(cm.orientation_jacobian == board::OrientationJacobian::kDecoupled);
  ControllerData data;
  initControllerData(cm, data);
  JointVector q = cm.posture;
  q(1) += 0.2;
  updateKinematics(cm, data, q);
  testing::AnalyticSphere sphere;
  sphere.centre = data.tcp_pose.translation - Vector3(0.01, 0.0, 0.09);
  sphere.radius = 0.08;
  const surface::SurfacePoint point = sphere.query(data.tcp_pose.translation);
  SurfaceCoordinates c;
  REQUIRE(computeSurfaceCoordinates(data.tcp_pose, data.tcp_jacobian, point, 0.3, c));
  CHECK((c.jacobian_decoupled.topRows<3>() - c.jacobian.topRows<3>()).norm() == 0.0);
  const Eigen::Matrix<double, 3, kDof> own = c.eps_rate * data.tcp_jacobian.bottomRows<3>();
  CHECK((c.jacobian_decoupled.bottomRows<3>() - own).norm() < 1e-12);
  // On a curved surface the exact rows differ by the surface's turning under the moving TCP.
  const Eigen::Matrix<double, 3, kDof> turning =
      c.eps_rate * c.desired_rotation_rate * data.tcp_jacobian.topRows<3>();
  CHECK((c.jacobian.bottomRows<3>() - (own - turning)).norm() < 1e-12);
  CHECK(turning.norm() > 1e-3);
}

TEST_CASE("a zero surface stiffness takes the two-solver path, continuous with the factored one") {
  // K_s1 = 0 (free sliding along s1) on the two-solver path against a small K_s1 on the factored
  // one: D = 2 xi (Lambda # K) is continuous in K, so the difference shrinks with K_s1.
  auto torque = [](double stiffness_s1, bool& filled_matrices) {
    ControllerModel cm = boardController();
    cm.surface_stiffness(0) = stiffness_s1;
    // The two paths floor different eigenvalues (ControllerModel::mobility_floor): away from a
    // singularity neither floor may act.
    cm.mobility_floor = 1e-12;
    ControllerData data;
    initControllerData(cm, data);
    ControllerInput input;
    input.mode = ControlMode::kSurfaceImpedance;
    input.q = cm.posture;
    input.q(1) += 0.1;
    input.qdot << 0.05, -0.1, 0.08, 0.1, -0.05, 0.1, 0.02;
    const testing::AnalyticPlane plane = planeBelow(cm, input.q, 0.01);
    updateKinematics(cm, data, input.q);
    const surface::SurfacePoint point = plane.query(data.tcp_pose.translation);
    input.surface_point = &point;
    input.surface.position << point.s.x() + 0.004, point.s.y() - 0.003, 0.005;
    input.surface.velocity << 0.01, 0.0, 0.0;
    ControllerOutput out;
    REQUIRE(controllerStep(cm, data, input, out) == StepStatus::kOk);
    CHECK(out.singular_directions == 0);
    filled_matrices = data.task_damping.norm() > 0.0;  // only the two-solver path forms them
    return JointVector(out.tau_unlimited);
  };
  bool two_solver_matrices = false, factored_matrices = true;
  const JointVector free_s1 = torque(0.0, two_solver_matrices);
  const double far = (torque(1e-2, factored_matrices) - free_s1).norm();
  const double near = (torque(1e-4, factored_matrices) - free_s1).norm();
  CHECK(two_solver_matrices);      // the K = 0 path went through the two solvers
  CHECK_FALSE(factored_matrices);  // K > 0 kept Lambda and D factored
  CHECK(free_s1.norm() > 1.0);
  CHECK(near < 0.5 * far);
  CHECK(near <= 1e-3 * free_s1.norm());
}
