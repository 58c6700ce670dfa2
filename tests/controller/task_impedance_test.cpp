// TaskImpedance: Lambda_rho and D_rho from one tracked eigenproblem must equal the two-solver
// reference (TaskInertia, then DoubleDiagonalisation), cold and warm-started, without allocating.
#include <random>

#include <catch2/catch.hpp>

#include "control/controller/impedance_damping.hpp"
#include "control/controller/task_impedance.hpp"
#include "control/controller/task_inertia.hpp"
#include "support/alloc_counter.hpp"

using namespace ius::controller;

namespace {

struct Problem {
  TaskJacobian jacobian;
  JointMatrix mass_inverse;
  Matrix6 mobility() const { return jacobian * mass_inverse * jacobian.transpose(); }
};

Problem randomProblem(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Problem p;
  for (int i = 0; i < kTaskDim; ++i)
    for (int j = 0; j < kDof; ++j) p.jacobian(i, j) = u(rng);
  JointMatrix a;
  for (int i = 0; i < kDof; ++i)
    for (int j = 0; j < kDof; ++j) a(i, j) = u(rng);
  p.mass_inverse = a * a.transpose() + 0.3 * JointMatrix::Identity();
  return p;
}

void reference(const Problem& p, const Vector6& k, double xi, Matrix6& inertia, Matrix6& damping) {
  TaskInertia ti;
  ti.compute(p.mobility(), 1e-12, inertia);
  DoubleDiagonalisation<kTaskDim> dd;
  const Matrix6 stiffness = k.asDiagonal();
  REQUIRE(dd.compute(stiffness, inertia, xi, damping));
}

const Vector6 kStiffness = (Vector6() << 800, 800, 600, 30, 30, 10).finished();

}  // namespace

TEST_CASE("one eigenproblem gives the Lambda and D of double diagonalisation") {
  std::mt19937 rng(11);
  TaskImpedance solver;
  for (int trial = 0; trial < 500; ++trial) {
    const Problem p = randomProblem(rng);
    Matrix6 inertia, damping, inertia_ref, damping_ref;
    solver.forgetWarmStart();
    REQUIRE(solver.compute(p.mobility(), kStiffness, 0.8, 1e-12, inertia, damping) == 0);
    CHECK(solver.lastWasCold());
    reference(p, kStiffness, 0.8, inertia_ref, damping_ref);
    CHECK((inertia - inertia_ref).norm() <= 1e-8 * inertia_ref.norm());
    CHECK((damping - damping_ref).norm() <= 1e-8 * damping_ref.norm());
  }
}

TEST_CASE("warm-started from the last cycle, a few Jacobi sweeps reach the same result") {
  std::mt19937 rng(5);
  std::normal_distribution<double> step(0.0, 1e-3);
  Problem p = randomProblem(rng);
  TaskImpedance solver;
  Matrix6 inertia, damping, inertia_ref, damping_ref;
  solver.compute(p.mobility(), kStiffness, 0.7, 1e-12, inertia, damping);
  int warm = 0;
  for (int cycle = 0; cycle < 2000; ++cycle) {
    // A slowly drifting J, as between 1 kHz cycles.
    for (int i = 0; i < kTaskDim; ++i)
      for (int j = 0; j < kDof; ++j) p.jacobian(i, j) += step(rng);
    solver.compute(p.mobility(), kStiffness, 0.7, 1e-12, inertia, damping);
    warm += !solver.lastWasCold();
    if (!solver.lastWasCold()) CHECK(solver.lastSweeps() <= TaskImpedance::kMaxSweeps);
    reference(p, kStiffness, 0.7, inertia_ref, damping_ref);
    REQUIRE((inertia - inertia_ref).norm() <= 1e-8 * inertia_ref.norm());
    REQUIRE((damping - damping_ref).norm() <= 1e-8 * damping_ref.norm());
  }
  CHECK(warm > 1900);  // the full solver is the exception
}

TEST_CASE("task impedance: near rank loss Lambda and D stay bounded, no allocation") {
  std::mt19937 rng(2);
  Problem p = randomProblem(rng);
  p.jacobian.row(5) = p.jacobian.row(4);  // two task directions the arm cannot tell apart
  TaskImpedance solver;
  Matrix6 inertia, damping;
  int floored = 0;
  const std::size_t allocations = ius::testing::countAllocations(
      [&] { floored = solver.compute(p.mobility(), kStiffness, 0.8, 1e-3, inertia, damping); });
  CHECK(allocations == 0);
  CHECK(floored == 1);
  CHECK(inertia.allFinite());
  CHECK(damping.allFinite());
  // Capped: no eigenvalue above max(K) / (floor * min(K)).
  Eigen::SelfAdjointEigenSolver<Matrix6> eigen(inertia);
  CHECK(eigen.eigenvalues().maxCoeff() <= 800.0 / (1e-3 * 10.0) * (1.0 + 1e-9));
}
