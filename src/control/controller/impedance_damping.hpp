#pragma once
// Damping by double diagonalisation (Albu-Schaeffer et al., ICRA 2003): solve K v = lambda M v
// with V^T M V = I, set Q = V^-T = M V and K0 = diag(lambda); then D = Q (2 xi sqrt(K0)) Q^T.
// Every mode of M xddot + D xdot + K x = 0 then has damping ratio xi. Fixed-size, no allocation.
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace ius::controller {

template <int N>
class DoubleDiagonalisation {
 public:
  using Matrix = Eigen::Matrix<double, N, N>;

  // stiffness: symmetric positive semi-definite; inertia: symmetric positive definite.
  // Returns false (damping untouched) if the inertia is not positive definite.
  bool compute(const Matrix& stiffness, const Matrix& inertia, double damping_ratio,
               Matrix& damping) {
    // Eigen's generalised solver does not report a failed Cholesky factor of the inertia.
    inertia_check_.compute(inertia);
    if (inertia_check_.info() != Eigen::Success) return false;
    solver_.compute(stiffness, inertia, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
    if (solver_.info() != Eigen::Success) return false;
    const Matrix& v = solver_.eigenvectors();
    q_.noalias() = inertia * v;  // V^-T, because V^T M V = I
    for (int i = 0; i < N; ++i) {
      // Rounding can leave a zero stiffness mode slightly negative.
      modal_(i) = 2.0 * damping_ratio * std::sqrt(std::max(0.0, solver_.eigenvalues()(i)));
    }
    damping.noalias() = q_ * modal_.asDiagonal() * q_.transpose();
    return damping.allFinite();
  }

  // Generalised eigenvalues of the last compute (the squared modal natural frequencies).
  const Eigen::Matrix<double, N, 1>& modalStiffness() const { return solver_.eigenvalues(); }

 private:
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> solver_{N};
  Eigen::LLT<Matrix> inertia_check_{N};
  Matrix q_ = Matrix::Zero();
  Eigen::Matrix<double, N, 1> modal_ = Eigen::Matrix<double, N, 1>::Zero();
};

}  // namespace ius::controller
