#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "control/controller/surface_coordinates.hpp"
#include "controller/analytic_surfaces.hpp"
#include "controller/test_robot.hpp"

using namespace ius;
using controller::SurfaceCoordinates;
using controller::TaskJacobian;
using controller::Vector6;

namespace {

template <typename Surface>
bool coordinatesAt(const Surface& surface, const model::JointVector& q, double psi,
                   SurfaceCoordinates& out) {
  const model::Model& robot = testing::simModel();
  const model::FrameIndex tcp = model::frameIndex(robot, "probe_tcp");
  model::Data data;
  model::forwardKinematics(robot, data, q);
  const model::Transform pose = model::framePose(robot, data, tcp);
  model::Jacobian jacobian;
  model::frameJacobian(robot, data, tcp, jacobian);
  return controller::computeSurfaceCoordinates(pose, jacobian, surface.query(pose.translation), psi,
                                               out);
}

template <typename Surface>
TaskJacobian finiteDifferenceJacobian(const Surface& surface, const model::JointVector& q,
                                      double psi) {
  const double h = 1e-6;
  TaskJacobian fd;
  for (int k = 0; k < model::kDof; ++k) {
    model::JointVector plus = q, minus = q;
    plus(k) += h;
    minus(k) -= h;
    SurfaceCoordinates a, b;
    REQUIRE(coordinatesAt(surface, plus, psi, a));
    REQUIRE(coordinatesAt(surface, minus, psi, b));
    fd.col(k) = (a.rho - b.rho) / (2.0 * h);
  }
  return fd;
}

template <typename Surface>
void checkJacobianAgainstFiniteDifferences(const Surface& surface, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> perturb(-0.3, 0.3);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    model::JointVector q = testing::homePosture();
    for (int i = 0; i < model::kDof; ++i) q(i) += perturb(rng);
    const double psi = angle(rng);
    SurfaceCoordinates analytic;
    REQUIRE(coordinatesAt(surface, q, psi, analytic));
    const TaskJacobian fd = finiteDifferenceJacobian(surface, q, psi);
    INFO("trial " << trial << "\nanalytic\n" << analytic.jacobian << "\nfd\n" << fd);
    CHECK((analytic.jacobian - fd).cwiseAbs().maxCoeff() < 1e-6);
  }
}

}  // namespace

TEST_CASE("J_rho matches central finite differences of rho(q) on a tilted plane") {
  testing::AnalyticPlane plane;
  plane.origin = Eigen::Vector3d(0.4, 0.05, 0.1);
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  plane.frame = tilt;
  checkJacobianAgainstFiniteDifferences(plane, 1);
}

TEST_CASE("J_rho matches central finite differences of rho(q) on a sphere") {
  testing::AnalyticSphere sphere;
  sphere.centre = Eigen::Vector3d(0.35, 0.05, 0.15);
  sphere.radius = 0.12;
  checkJacobianAgainstFiniteDifferences(sphere, 2);
}

TEST_CASE("surfaceRate is J_rho qdot, without the exact J the decoupled one is unchanged") {
  testing::AnalyticSphere sphere;
  sphere.centre = Eigen::Vector3d(0.35, 0.05, 0.15);
  sphere.radius = 0.12;
  const model::Model& robot = testing::simModel();
  const model::FrameIndex tcp = model::frameIndex(robot, "probe_tcp");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 50; ++trial) {
    model::JointVector q = testing::homePosture();
    model::JointVector qdot;
    for (int i = 0; i < model::kDof; ++i) {
      q(i) += u(rng);
      qdot(i) = u(rng);
    }
    model::Data data;
    model::forwardKinematics(robot, data, q);
    const model::Transform pose = model::framePose(robot, data, tcp);
    model::Jacobian jacobian;
    model::frameJacobian(robot, data, tcp, jacobian);
    const surface::SurfacePoint point = sphere.query(pose.translation);
    SurfaceCoordinates full, lean;
    REQUIRE(controller::computeSurfaceCoordinates(pose, jacobian, point, 0.4, full));
    REQUIRE(controller::computeSurfaceCoordinates(pose, jacobian, point, 0.4, lean, false));
    const Vector6 rate = controller::surfaceRate(full, point, jacobian.topRows<3>() * qdot,
                                                 jacobian.bottomRows<3>() * qdot);
    const Vector6 expected = full.jacobian * qdot;
    CHECK((rate - expected).norm() <= 1e-12 * (1.0 + expected.norm()));
    CHECK(lean.jacobian.norm() == 0.0);
    CHECK((lean.jacobian_decoupled - full.jacobian_decoupled).norm() == 0.0);
    CHECK((lean.rho - full.rho).norm() == 0.0);
  }
}

TEST_CASE("rho measures chart position, signed distance and the orientation error") {
  testing::AnalyticPlane plane;  // z = 0, t1 = x
  model::Transform pose;
  pose.translation = Eigen::Vector3d(0.1, -0.2, 0.03);
  const double psi = 0.4;
  const Eigen::Matrix3d desired = controller::desiredProbeRotation(plane.frame, psi);
  // The probe axis points into the surface, and the frame is a rotation.
  CHECK((desired.col(2) + plane.frame.col(2)).norm() < 1e-12);
  CHECK(std::abs(desired.determinant() - 1.0) < 1e-12);
  CHECK((desired.col(0) - (std::cos(psi) * plane.frame.col(0) - std::sin(psi) * plane.frame.col(1)))
            .norm() < 1e-12);

  const double turn = 0.2;  // about the probe axis
  pose.rotation = desired * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const model::Jacobian jacobian = model::Jacobian::Zero();
  SurfaceCoordinates out;
  REQUIRE(controller::computeSurfaceCoordinates(pose, jacobian, plane.query(pose.translation), psi,
                                                out));
  CHECK(out.rho(0) == Approx(0.1));
  CHECK(out.rho(1) == Approx(-0.2));
  CHECK(out.rho(2) == Approx(0.03));
  CHECK(out.rho.tail<3>().isApprox(Eigen::Vector3d(0, 0, std::sin(turn / 2)), 1e-12));
  CHECK(out.axis_misalignment_rad == Approx(0.0).margin(1e-7));

  const double tilt = 0.25;  // about the probe x axis: the axis leaves the normal by `tilt`
  pose.rotation = desired * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  REQUIRE(controller::computeSurfaceCoordinates(pose, jacobian, plane.query(pose.translation), psi,
                                                out));
  CHECK(out.rho.tail<3>().isApprox(Eigen::Vector3d(std::sin(tilt / 2), 0, 0), 1e-12));
  CHECK(out.axis_misalignment_rad == Approx(tilt));
}

TEST_CASE("an invalid surface point is refused and leaves the coordinates unchanged") {
  surface::SurfacePoint point;  // valid = false
  SurfaceCoordinates out;
  out.rho.setConstant(7.0);
  CHECK_FALSE(controller::computeSurfaceCoordinates(model::Transform{}, model::Jacobian::Zero(),
                                                    point, 0.0, out));
  CHECK(out.rho == Vector6::Constant(7.0));
  point.valid = true;
  point.signed_distance = std::nan("");
  CHECK_FALSE(controller::computeSurfaceCoordinates(model::Transform{}, model::Jacobian::Zero(),
                                                    point, 0.0, out));
  CHECK(out.rho == Vector6::Constant(7.0));
}
