// Checks that need no reference implementation: physical identities and finite differences.
#include <limits>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "control/model/mass_factor_solve.hpp"
#include "control/model/model_builder.hpp"
#include "support/alloc_counter.hpp"
#include "support/random_configurations.hpp"

namespace {

using namespace ius;

struct Fixture {
  board::Board board = board::loadBoard(IUS_BOARDS_DIR "/sim");
  model::Model model = model::buildModel(board);
  model::Data data;

  model::JointMatrix massAt(const model::JointVector& q) {
    model::forwardKinematics(model, data, q);
    return model::computeMassMatrix(model, data);
  }
  // Potential energy V(q) = -sum m_i gravity . c_i, whose gradient is g(q).
  double potential(const model::JointVector& q) {
    model::forwardKinematics(model, data, q);
    double energy = 0.0;
    for (int i = 0; i < model::kDof; ++i) {
      const auto& inertia = model.joints[static_cast<std::size_t>(i)].inertia;
      energy -= inertia.mass *
                model.gravity.dot(data.joint_pose[static_cast<std::size_t>(i)] * inertia.com);
    }
    return energy;
  }
};

}  // namespace

TEST_CASE("mass matrix is symmetric positive definite", "[model]") {
  Fixture f;
  std::mt19937_64 rng(1);
  for (int n = 0; n < 500; ++n) {
    const model::JointMatrix mass = f.massAt(testing::randomConfiguration(f.model, rng));
    CHECK((mass - mass.transpose()).norm() < 1e-12);
    const Eigen::SelfAdjointEigenSolver<model::JointMatrix> eigen(mass);
    CHECK(eigen.eigenvalues().minCoeff() > 1e-4);
    REQUIRE(model::factorizeMassMatrix(f.data));
    const model::JointVector rhs = model::JointVector::Random();
    CHECK((mass * model::solveMass(f.data, rhs) - rhs).norm() < 1e-9);
    // The fixed-size factor is Eigen's (the reference), to rounding.
    const Eigen::LLT<model::JointMatrix> reference(mass);
    const model::JointMatrix lower = f.data.mass_factor.triangularView<Eigen::Lower>();
    const model::JointMatrix reference_lower = reference.matrixL();
    CHECK((lower - reference_lower).norm() <= 1e-12 * reference_lower.norm());
  }
  // Not positive definite, or not finite: refused.
  f.data.mass = model::JointMatrix::Identity();
  f.data.mass(4, 4) = -1e-3;
  CHECK_FALSE(model::factorizeMassMatrix(f.data));
  f.data.mass = model::JointMatrix::Identity();
  f.data.mass(2, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(model::factorizeMassMatrix(f.data));
}

TEST_CASE("qdot^T (Mdot - 2C) qdot = 0: Coriolis torque is consistent with M", "[model]") {
  Fixture f;
  std::mt19937_64 rng(2);
  const double h = 1e-6;
  for (int n = 0; n < 500; ++n) {
    const model::JointVector q = testing::randomConfiguration(f.model, rng);
    const model::JointVector qdot = testing::randomVelocity(f.model, rng);
    const model::JointMatrix mass_dot = (f.massAt(q + h * qdot) - f.massAt(q - h * qdot)) / (2 * h);
    model::forwardKinematics(f.model, f.data, q);
    const model::JointVector coriolis = model::computeCoriolis(f.model, f.data, qdot);
    const double power_mdot = qdot.dot(mass_dot * qdot);
    const double power_c = qdot.dot(coriolis);
    CHECK(std::abs(power_mdot - 2.0 * power_c) < 1e-6 * std::max(1.0, std::abs(power_mdot)));
  }
}

TEST_CASE("gravity torque is the gradient of potential energy", "[model]") {
  Fixture f;
  std::mt19937_64 rng(3);
  const double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const model::JointVector q = testing::randomConfiguration(f.model, rng);
    model::JointVector gradient;
    for (int i = 0; i < model::kDof; ++i) {
      const model::JointVector step = model::JointVector::Unit(i) * h;
      gradient[i] = (f.potential(q + step) - f.potential(q - step)) / (2 * h);
    }
    model::forwardKinematics(f.model, f.data, q);
    CHECK((model::computeGravity(f.model, f.data) - gradient).norm() < 1e-6);
  }
}

TEST_CASE("Jacobian is the derivative of forward kinematics", "[model]") {
  Fixture f;
  const model::FrameIndex tcp = model::frameIndex(f.model, "probe_tcp");
  std::mt19937_64 rng(4);
  const double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const model::JointVector q = testing::randomConfiguration(f.model, rng);
    model::forwardKinematics(f.model, f.data, q);
    model::Jacobian jacobian;
    model::frameJacobian(f.model, f.data, tcp, jacobian);
    const model::Transform pose = model::framePose(f.model, f.data, tcp);
    for (int i = 0; i < model::kDof; ++i) {
      model::forwardKinematics(f.model, f.data, q + model::JointVector::Unit(i) * h);
      const model::Transform plus = model::framePose(f.model, f.data, tcp);
      model::forwardKinematics(f.model, f.data, q - model::JointVector::Unit(i) * h);
      const model::Transform minus = model::framePose(f.model, f.data, tcp);
      const Eigen::Vector3d velocity = (plus.translation - minus.translation) / (2 * h);
      // Angular velocity from the skew part of Rdot R^T.
      const Eigen::Matrix3d skew =
          (plus.rotation - minus.rotation) / (2 * h) * pose.rotation.transpose();
      const Eigen::Vector3d omega(skew(2, 1), skew(0, 2), skew(1, 0));
      CHECK((velocity - jacobian.block<3, 1>(0, i)).norm() < 1e-7);
      CHECK((omega - jacobian.block<3, 1>(3, i)).norm() < 1e-7);
    }
  }
}

TEST_CASE("inverse dynamics equals M qddot + C qdot + g", "[model]") {
  Fixture f;
  std::mt19937_64 rng(5);
  for (int n = 0; n < 200; ++n) {
    const model::JointVector q = testing::randomConfiguration(f.model, rng);
    const model::JointVector qdot = testing::randomVelocity(f.model, rng);
    const model::JointVector qddot = model::JointVector::Random() * 5.0;
    model::forwardKinematics(f.model, f.data, q);
    const model::JointVector expected = model::computeMassMatrix(f.model, f.data) * qddot +
                                        model::computeCoriolis(f.model, f.data, qdot) +
                                        model::computeGravity(f.model, f.data);
    const model::JointVector tau = model::inverseDynamics(f.model, f.data, qdot, qddot);
    CHECK((tau - expected).norm() < 1e-9 * std::max(1.0, expected.norm()));
  }
}

TEST_CASE("the model functions make no heap allocation", "[model][rt]") {
  Fixture f;
  const model::FrameIndex tcp = model::frameIndex(f.model, "probe_tcp");
  std::mt19937_64 rng(6);
  const model::JointVector q = testing::randomConfiguration(f.model, rng);
  const model::JointVector qdot = testing::randomVelocity(f.model, rng);
  model::Jacobian jacobian;
  double sink = 0.0;
  const std::size_t allocations = testing::countAllocations([&] {
    for (int n = 0; n < 100; ++n) {
      model::forwardKinematics(f.model, f.data, q);
      sink += model::framePose(f.model, f.data, tcp).translation.x();
      model::frameJacobian(f.model, f.data, tcp, jacobian);
      model::computeGravity(f.model, f.data);
      model::computeMassMatrix(f.model, f.data);
      model::factorizeMassMatrix(f.data);
      model::computeCoriolis(f.model, f.data, qdot);
      sink += model::inverseDynamics(f.model, f.data, qdot, qdot).sum();
    }
  });
  CHECK(allocations == 0);
  CHECK(std::isfinite(sink));
  // The counter itself must see allocations, or the check above proves nothing.
  int* volatile escaped = nullptr;
  CHECK(testing::countAllocations([&] { escaped = new int(1); }) == 1);
  delete escaped;
  CHECK(testing::countAllocations([] {
          Eigen::VectorXd v(64);
          v.setZero();
        }) == 1);
}
