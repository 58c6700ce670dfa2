#include "support/kdl_reference.hpp"

#include <stdexcept>

#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "control/model/model_builder.hpp"

namespace ius::testing {

namespace {

KDL::Frame toKdl(const board::Offset& offset) {
  return KDL::Frame(KDL::Rotation::RPY(offset.rpy.x(), offset.rpy.y(), offset.rpy.z()),
                    KDL::Vector(offset.xyz.x(), offset.xyz.y(), offset.xyz.z()));
}

}  // namespace

KdlReference::KdlReference(const board::Board& board, const std::string& frame) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(board.robot.urdf.string(), tree)) {
    throw std::runtime_error("kdl_parser could not read " + board.robot.urdf.string());
  }
  if (!tree.getChain(board.robot.base_link, board.robot.flange_link, chain_)) {
    throw std::runtime_error("KDL: no chain " + board.robot.base_link + " -> " +
                             board.robot.flange_link);
  }
  for (const auto& payload : board.robot.payloads) {
    const auto& i = payload.inertia;
    const KDL::RigidBodyInertia inertia(
        payload.mass_kg, KDL::Vector(payload.com_m.x(), payload.com_m.y(), payload.com_m.z()),
        KDL::RotationalInertia(i[0], i[1], i[2], i[3], i[4], i[5]));
    chain_.addSegment(KDL::Segment(payload.name, KDL::Joint(KDL::Joint::None),
                                   KDL::Frame::Identity(), inertia));
  }
  if (frame != "flange") {
    const board::ToolFrame* tool = board.frame(frame);
    if (tool == nullptr) throw std::runtime_error("board has no frame " + frame);
    chain_.addSegment(KDL::Segment(frame, KDL::Joint(KDL::Joint::None), toKdl(tool->on_flange)));
  }
  const KDL::Vector gravity(board.robot.gravity.x(), board.robot.gravity.y(),
                            board.robot.gravity.z());
  fk_ = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain_);
  jacobian_ = std::make_unique<KDL::ChainJntToJacSolver>(chain_);
  dynamics_ = std::make_unique<KDL::ChainDynParam>(chain_, gravity);
  const unsigned joints = chain_.getNrOfJoints();
  q_.resize(joints);
  qdot_.resize(joints);
  out_.resize(joints);
  jac_.resize(joints);
  mass_.resize(joints);
}

model::Transform KdlReference::pose(const model::JointVector& q) {
  q_.data = q;
  fk_->JntToCart(q_, frame_);
  model::Transform out;
  for (int r = 0; r < 3; ++r) {
    out.translation[r] = frame_.p[r];
    for (int c = 0; c < 3; ++c) out.rotation(r, c) = frame_.M(r, c);
  }
  return out;
}

model::Jacobian KdlReference::jacobian(const model::JointVector& q) {
  q_.data = q;
  jacobian_->JntToJac(q_, jac_);
  return jac_.data;
}

model::JointVector KdlReference::gravity(const model::JointVector& q) {
  q_.data = q;
  dynamics_->JntToGravity(q_, out_);
  return out_.data;
}

model::JointMatrix KdlReference::mass(const model::JointVector& q) {
  q_.data = q;
  dynamics_->JntToMass(q_, mass_);
  return mass_.data;
}

model::JointVector KdlReference::coriolis(const model::JointVector& q,
                                          const model::JointVector& qdot) {
  q_.data = q;
  qdot_.data = qdot;
  dynamics_->JntToCoriolis(q_, qdot_, out_);
  return out_.data;
}

void KdlReference::step(const model::JointVector& q) {
  q_.data = q;
  fk_->JntToCart(q_, frame_);
  jacobian_->JntToJac(q_, jac_);
  dynamics_->JntToGravity(q_, out_);
  dynamics_->JntToMass(q_, mass_);
}

}  // namespace ius::testing
