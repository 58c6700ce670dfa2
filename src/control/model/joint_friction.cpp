#include "control/model/joint_friction.hpp"

#include <cmath>

namespace ius::model {

board::JointArray gazFrictionTorque(const board::GazFriction& friction,
                                    const board::JointArray& qdot) {
  board::JointArray tau;
  for (int i = 0; i < board::kArmDof; ++i) {
    const double phi1 = friction.phi1[i];
    const double phi2 = friction.phi2[i];
    const double phi3 = friction.phi3[i];
    tau[i] =
        phi1 / (1.0 + std::exp(-phi2 * (qdot[i] + phi3))) - phi1 / (1.0 + std::exp(-phi2 * phi3));
  }
  return tau;
}

}  // namespace ius::model
