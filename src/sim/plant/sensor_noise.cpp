#include "sim/plant/sensor_noise.hpp"

namespace ius::sim {

void SensorNoise::reseed(std::uint64_t seed) {
  engine_.seed(seed);
  normal_.reset();
}

double SensorNoise::sample(double sigma) {
  if (sigma == 0.0) return 0.0;
  return sigma * normal_(engine_);
}

}  // namespace ius::sim
