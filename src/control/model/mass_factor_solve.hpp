#pragma once
// Triangular solves with the Cholesky factor M = L L^T that factorizeMassMatrix left in Data, for
// a fixed number of right-hand sides. Eigen routes a matrix right-hand side through its blocked
// general solver even at 7x7; these loops are what that solve needs and nothing more.
// Rows are contiguous (row-major), so each step updates a whole row at once. Both need a
// successful factorizeMassMatrix (it also leaves the reciprocal diagonal).
#include "control/model/model.hpp"

namespace ius::model {

template <int Cols>
using JointRows = Eigen::Matrix<double, kDof, Cols, Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor>;

// b <- L^-1 b.
template <int Cols>
void solveMassLowerInPlace(const Data& data, JointRows<Cols>& b) {
  const JointMatrix& l = data.mass_factor;
  for (int i = 0; i < kDof; ++i) {
    for (int k = 0; k < i; ++k) b.row(i) -= l(i, k) * b.row(k);
    b.row(i) *= data.mass_factor_diagonal_inverse(i);
  }
}

// b <- L^-T b.
template <int Cols>
void solveMassUpperInPlace(const Data& data, JointRows<Cols>& b) {
  const JointMatrix& l = data.mass_factor;
  for (int i = kDof - 1; i >= 0; --i) {
    for (int k = i + 1; k < kDof; ++k) b.row(i) -= l(k, i) * b.row(k);
    b.row(i) *= data.mass_factor_diagonal_inverse(i);
  }
}

// M^-1 b (off the hot path: tests and tools).
inline JointVector solveMass(const Data& data, const JointVector& b) {
  JointRows<1> x = b;
  solveMassLowerInPlace(data, x);
  solveMassUpperInPlace(data, x);
  return x;
}

}  // namespace ius::model
