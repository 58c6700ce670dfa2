#include "control/controller/task_inertia.hpp"

namespace ius::controller {

int TaskInertia::compute(const TaskJacobian& jacobian, const JointMatrix& mass_inverse,
                         double eigen_floor, Matrix6& inertia) {
  minv_jt_.noalias() = mass_inverse * jacobian.transpose();
  mobility_.noalias() = jacobian * minv_jt_;
  solver_.compute(mobility_, Eigen::ComputeEigenvectors);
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
