#pragma once
// Joint friction of the Panda as identified by Gaz et al. (RA-L 2019): a sigmoid in the joint
// velocity, shifted so that it is zero at rest. It is the torque friction consumes, so the joint
// receives tau - tau_f.
#include "board/board.hpp"

namespace ius::sim {

using JointVector = board::JointArray;

JointVector gazFrictionTorque(const board::GazFriction& friction, const JointVector& qdot);

}  // namespace ius::sim
