#include "control/model/joint_friction.hpp"

#include <cmath>

namespace ius::model {

board::JointArray gazFrictionAtRest(const board::GazFriction& friction) {
  board::JointArray at_rest;
  for (int i = 0; i < board::kArmDof; ++i) {
    at_rest[i] = friction.phi1[i] / (1.0 + std::exp(-friction.phi2[i] * friction.phi3[i]));
  }
  return at_rest;
}

board::JointArray gazFrictionTorque(const board::GazFriction& friction,
                                    const board::JointArray& at_rest,
                                    const board::JointArray& qdot) {
  board::JointArray tau;
  for (int i = 0; i < board::kArmDof; ++i) {
    tau[i] = friction.phi1[i] / (1.0 + std::exp(-friction.phi2[i] * (qdot[i] + friction.phi3[i]))) -
             at_rest[i];
  }
  return tau;
}

board::JointArray gazFrictionTorque(const board::GazFriction& friction,
                                    const board::JointArray& qdot) {
  return gazFrictionTorque(friction, gazFrictionAtRest(friction), qdot);
}

}  // namespace ius::model
