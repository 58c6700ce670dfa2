#pragma once
// Seeded white Gaussian noise for the simulated sensors: the same seed gives the same sequence
// on the same standard library, so closed-loop runs are reproducible.
#include <cstdint>
#include <random>

namespace ius::sim {

class SensorNoise {
 public:
  explicit SensorNoise(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed);
  // One sample of N(0, sigma^2); exactly 0 (and no draw) when sigma is 0.
  double sample(double sigma);

 private:
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace ius::sim
