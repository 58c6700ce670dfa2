#pragma once
// Seeded random joint configurations and velocities within a model's limits.
#include <random>

#include "control/model/model.hpp"

namespace ius::testing {

inline model::JointVector randomConfiguration(const model::Model& model, std::mt19937_64& rng) {
  model::JointVector q;
  for (int i = 0; i < model::kDof; ++i) {
    std::uniform_real_distribution<double> dist(model.limits.position_min[i],
                                                model.limits.position_max[i]);
    q[i] = dist(rng);
  }
  return q;
}

inline model::JointVector randomVelocity(const model::Model& model, std::mt19937_64& rng) {
  model::JointVector qdot;
  for (int i = 0; i < model::kDof; ++i) {
    std::uniform_real_distribution<double> dist(-model.limits.velocity_max[i],
                                                model.limits.velocity_max[i]);
    qdot[i] = dist(rng);
  }
  return qdot;
}

}  // namespace ius::testing
