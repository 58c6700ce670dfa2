#pragma once
// Joint friction of the Panda as identified by Gaz et al. (RA-L 2019): a sigmoid in the joint
// velocity, shifted so that it is zero at rest. It is the torque friction consumes, so the joint
// receives tau - tau_f. The plant applies it; the controller feeds it forward (a fraction of the
// identified model, on the measured velocity). Allocation-free.
#include "board/board.hpp"

namespace ius::model {

board::JointArray gazFrictionTorque(const board::GazFriction& friction,
                                    const board::JointArray& qdot);

// The sigmoid's value at rest, phi1 / (1 + exp(-phi2 phi3)): a constant of the model, computed
// once so that a cycle pays for one exponential per joint instead of two.
board::JointArray gazFrictionAtRest(const board::GazFriction& friction);
board::JointArray gazFrictionTorque(const board::GazFriction& friction,
                                    const board::JointArray& at_rest,
                                    const board::JointArray& qdot);

}  // namespace ius::model
