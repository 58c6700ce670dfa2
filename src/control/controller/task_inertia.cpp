#include "control/controller/task_inertia.hpp"

namespace ius::controller {

int TaskInertia::compute(const Matrix6& mobility, double eigen_floor, Matrix6& inertia) {
  solver_.compute(mobility, Eigen::ComputeEigenvectors);
  int floored = 0;
  for (int i = 0; i < kTaskDim; ++i) {
    const double value = solver_.eigenvalues()(i);
    if (!(value >= eigen_floor)) ++floored;  // also catches NaN
    inverse_eigen_(i) = 1.0 / (value >= eigen_floor ? value : eigen_floor);
  }
  const Matrix6& v = solver_.eigenvectors();
  inertia.noalias() = v * inverse_eigen_.asDiagonal() * v.transpose();
  return floored;
}

}  // namespace ius::controller
