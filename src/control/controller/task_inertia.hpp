#pragma once
// Lambda = (J M^-1 J^T)^-1 for a 6x7 task Jacobian, regularised so that it stays bounded when
// J loses rank: eigenvalues of J M^-1 J^T below a floor are raised to it. Away from singularities
// the result is exact; at them Lambda is capped at 1/floor, and everything built from it (D, the
// null-space projector, the torques) stays finite.
#include <Eigen/Eigenvalues>

#include "control/controller/controller_types.hpp"

namespace ius::controller {

class TaskInertia {
 public:
  // mobility: A = J M^-1 J^T. Returns the number of eigenvalues that were raised to the floor.
  int compute(const Matrix6& mobility, double eigen_floor, Matrix6& inertia);

  // Smallest eigenvalue of J M^-1 J^T in the last compute (before flooring).
  double smallestMobility() const { return solver_.eigenvalues()(0); }

 private:
  Eigen::SelfAdjointEigenSolver<Matrix6> solver_{kTaskDim};
  Vector6 inverse_eigen_ = Vector6::Zero();
};

}  // namespace ius::controller
