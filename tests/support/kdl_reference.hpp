#pragma once
// KDL solvers for one frame of a board's robot, built by kdl_parser from the same URDF, with the
// board's payloads added as fixed segments: the reference our model must agree with.
#include <memory>
#include <string>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "board/board.hpp"
#include "control/model/model.hpp"

namespace ius::testing {

class KdlReference {
 public:
  // The chain base -> flange, then the payloads, then `frame` (a board tool frame or "flange").
  KdlReference(const board::Board& board, const std::string& frame);

  model::Transform pose(const model::JointVector& q);
  model::Jacobian jacobian(const model::JointVector& q);
  model::JointVector gravity(const model::JointVector& q);
  model::JointMatrix mass(const model::JointVector& q);
  model::JointVector coriolis(const model::JointVector& q, const model::JointVector& qdot);

  // All four solvers the RT loop needs, as one step (for the benchmark).
  void step(const model::JointVector& q);
  const KDL::Chain& chain() const { return chain_; }

 private:
  KDL::Chain chain_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jacobian_;
  std::unique_ptr<KDL::ChainDynParam> dynamics_;
  KDL::JntArray q_, qdot_, out_;
  KDL::Frame frame_;
  KDL::Jacobian jac_;
  KDL::JntSpaceInertiaMatrix mass_;
};

}  // namespace ius::testing
