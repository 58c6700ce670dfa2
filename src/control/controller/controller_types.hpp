#pragma once
// Fixed-size types shared by the controller's files.
#include <Eigen/Core>

#include "control/model/model.hpp"

namespace ius::controller {

inline constexpr int kDof = model::kDof;
inline constexpr int kTaskDim = 6;  // rho = (s1, s2, d, eps_x, eps_y, eps_z)

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, kTaskDim, 1>;
using Matrix6 = Eigen::Matrix<double, kTaskDim, kTaskDim>;
using JointVector = model::JointVector;
using JointMatrix = model::JointMatrix;
using TaskJacobian = Eigen::Matrix<double, kTaskDim, kDof>;  // J_rho: qdot -> rhodot
using TaskJacobianTranspose = Eigen::Matrix<double, kDof, kTaskDim>;

}  // namespace ius::controller
