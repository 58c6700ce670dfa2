#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "control/controller/impedance_damping.hpp"
#include "support/alloc_counter.hpp"

using ius::controller::DoubleDiagonalisation;

namespace {

template <int N>
Eigen::Matrix<double, N, N> randomSpd(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) a(i, j) = u(rng);
  return scale * (a * a.transpose() + 0.5 * Eigen::Matrix<double, N, N>::Identity());
}

// Damping ratios of the modes of M xdd + D xd + K x = 0, from the eigenvalues of the state matrix.
template <int N>
Eigen::VectorXd closedLoopDampingRatios(const Eigen::Matrix<double, N, N>& m,
                                        const Eigen::Matrix<double, N, N>& d,
                                        const Eigen::Matrix<double, N, N>& k) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * N, 2 * N);
  a.topRightCorner(N, N).setIdentity();
  a.bottomLeftCorner(N, N) = -m.inverse() * k;
  a.bottomRightCorner(N, N) = -m.inverse() * d;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a);
  Eigen::VectorXd ratios(2 * N);
  for (int i = 0; i < 2 * N; ++i) {
    const std::complex<double> lambda = solver.eigenvalues()(i);
    ratios(i) = -lambda.real() / std::abs(lambda);
  }
  return ratios;
}

}  // namespace

TEST_CASE("double diagonalisation gives 2 xi sqrt(k m) for decoupled (1-D) axes") {
  Eigen::Matrix<double, 6, 6> k = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
  const double stiffness[6] = {800, 800, 600, 30, 30, 10};
  const double mass[6] = {2.0, 3.5, 1.2, 0.05, 0.02, 0.01};
  for (int i = 0; i < 6; ++i) {
    k(i, i) = stiffness[i];
    m(i, i) = mass[i];
  }
  DoubleDiagonalisation<6> design;
  Eigen::Matrix<double, 6, 6> d;
  REQUIRE(design.compute(k, m, 0.7, d));
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double expected = i == j ? 2.0 * 0.7 * std::sqrt(stiffness[i] * mass[i]) : 0.0;
      CHECK(d(i, j) == Approx(expected).margin(1e-9));
    }
  }
}

TEST_CASE("every closed-loop mode has the board's damping ratio (coupled inertia, 6 and 7 DoF)") {
  std::mt19937 rng(7);
  for (double xi : {0.5, 0.7, 0.8}) {
    const Eigen::Matrix<double, 6, 6> m = randomSpd<6>(rng, 1.0);
    Eigen::Matrix<double, 6, 6> k = Eigen::Matrix<double, 6, 6>::Zero();
    k.diagonal() << 800, 800, 600, 30, 30, 10;
    DoubleDiagonalisation<6> design;
    Eigen::Matrix<double, 6, 6> d;
    REQUIRE(design.compute(k, m, xi, d));
    CHECK((d - d.transpose()).norm() < 1e-9 * d.norm());
    const Eigen::VectorXd ratios = closedLoopDampingRatios<6>(m, d, k);
    for (int i = 0; i < ratios.size(); ++i) CHECK(ratios(i) == Approx(xi).epsilon(1e-7));

    const Eigen::Matrix<double, 7, 7> m7 = randomSpd<7>(rng, 0.5);
    const Eigen::Matrix<double, 7, 7> k7 = randomSpd<7>(rng, 100.0);
    DoubleDiagonalisation<7> design7;
    Eigen::Matrix<double, 7, 7> d7;
    REQUIRE(design7.compute(k7, m7, xi, d7));
    const Eigen::VectorXd ratios7 = closedLoopDampingRatios<7>(m7, d7, k7);
    for (int i = 0; i < ratios7.size(); ++i) CHECK(ratios7(i) == Approx(xi).epsilon(1e-7));
  }
}

TEST_CASE("double diagonalisation allocates nothing and refuses an indefinite inertia") {
  std::mt19937 rng(3);
  const Eigen::Matrix<double, 6, 6> m = randomSpd<6>(rng, 1.0);
  Eigen::Matrix<double, 6, 6> k = Eigen::Matrix<double, 6, 6>::Identity() * 100.0;
  DoubleDiagonalisation<6> design;
  Eigen::Matrix<double, 6, 6> d;
  bool ok = false;
  const std::size_t allocations =
      ius::testing::countAllocations([&] { ok = design.compute(k, m, 0.7, d); });
  CHECK(ok);
  CHECK(allocations == 0);
  Eigen::Matrix<double, 6, 6> bad = m;
  bad(2, 2) = -5.0;
  d.setConstant(3.0);
  CHECK_FALSE(design.compute(k, bad, 0.7, d));
  CHECK(d == Eigen::Matrix<double, 6, 6>::Constant(3.0));
}
