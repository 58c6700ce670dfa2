#pragma once
// Lambda_rho and the double-diagonalisation damping D_rho from one symmetric 6x6 eigenproblem,
// tracked from cycle to cycle.
//
// With a diagonal K > 0 and the mobility A = J M^-1 J^T, let B = K^1/2 A K^1/2 = U W^2 U^T (W^2:
// the squared modal natural frequencies). Then
//   Lambda = A^-1           = K^1/2 U W^-2 U^T K^1/2,
//   D = 2 xi (Lambda # K)   = 2 xi K^1/2 U W^-1 U^T K^1/2,
// which is exactly the D of double diagonalisation (DoubleDiagonalisation<6> of K and Lambda:
// the geometric mean Lambda # K is what Q diag(sqrt(k0)) Q^T evaluates to), at the cost of one
// eigenproblem instead of two plus a Cholesky factor. B changes little between 1 kHz cycles, so
// the eigenvectors of the last cycle nearly diagonalise it: a Jacobi sweep from them (round-robin
// order, three independent rotations per round), then
// a first-order perturbation step (or more sweeps where modes are close), converges to machine
// precision, and only when it does not (a jump, the first cycle) is Eigen's full solver run. Near a
// singularity the modes whose W^2 falls below mobility_floor * min(K) are raised to it, so Lambda
// and D stay bounded. Lambda and D are kept factored, S diag(.) S^T with S = K^1/2 U, and applied
// to vectors. Fixed-size, no allocation.
#include <Eigen/Eigenvalues>

#include "control/controller/controller_types.hpp"

namespace ius::controller {

class TaskImpedance {
 public:
  // stiffness: the diagonal of K, every entry > 0 (the caller falls back to the two-solver path
  // otherwise). Returns the number of modes raised to the floor.
  // mobility: A = J M^-1 J^T (symmetric positive semi-definite). Tracks the eigenproblem and
  // keeps Lambda and D in factored form, S diag(.) S^T with S = K^1/2 U.
  int update(const Matrix6& mobility, const Vector6& stiffness, double damping_ratio,
             double mobility_floor);
  // Lambda x and D x from the factors (72 multiply-adds each instead of forming the matrices:
  // the RT law only ever needs them applied to vectors).
  Vector6 applyInertia(const Vector6& x) const;
  Vector6 applyDamping(const Vector6& x) const;
  // Lambda and D as matrices, from the last update.
  void matrices(Matrix6& inertia, Matrix6& damping) const;
  // update, then matrices.
  int compute(const Matrix6& mobility, const Vector6& stiffness, double damping_ratio,
              double mobility_floor, Matrix6& inertia, Matrix6& damping);

  // How the last update solved the eigenproblem.
  int lastSweeps() const { return last_sweeps_; }  // Jacobi sweeps from the warm start
  bool lastWasCold() const { return last_cold_; }  // the full solver ran
  void forgetWarmStart() { warm_ = false; }

  static constexpr int kMaxSweeps = 4;

 private:
  bool jacobiFromWarmStart(const Matrix6& b);
  bool finishByPerturbation(const Matrix6& v);
  void sweepInParallelOrder(Matrix6& v);

  Eigen::SelfAdjointEigenSolver<Matrix6> solver_{kTaskDim};
  Matrix6 b_ = Matrix6::Zero();
  Matrix6 rotated_ = Matrix6::Zero();
  Matrix6 vectors_ = Matrix6::Identity();     // U, the tracked eigenvectors
  Vector6 values_ = Vector6::Zero();          // W^2
  Matrix6 scaled_ = Matrix6::Zero();          // S = K^1/2 U
  Vector6 inverse_square_ = Vector6::Zero();  // W^-2 (floored): Lambda = S W^-2 S^T
  Vector6 damping_modal_ = Vector6::Zero();   // 2 xi W^-1: D = S (2 xi W^-1) S^T
  bool warm_ = false;
  int last_sweeps_ = 0;
  bool last_cold_ = true;
};

}  // namespace ius::controller
