// The RT model step (FK of the probe TCP, Jacobian, gravity, mass matrix) against KDL's solvers
// for the same set, on the same random configurations, in the same run.
#include <chrono>
#include <random>
#include <vector>

#include "bench/bench_registry.hpp"
#include "control/model/model_builder.hpp"
#include "support/alloc_counter.hpp"
#include "support/kdl_reference.hpp"
#include "support/random_configurations.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kConfigurations = 1000;
constexpr int kRounds = 20;

template <typename Step>
std::vector<double> timeEach(const std::vector<ius::model::JointVector>& configurations, Step&& step) {
  std::vector<double> samples;
  samples.reserve(configurations.size() * kRounds);
  for (int round = 0; round < kRounds; ++round) {
    for (const auto& q : configurations) {
      const auto start = Clock::now();
      step(q);
      const auto stop = Clock::now();
      samples.push_back(std::chrono::duration<double, std::nano>(stop - start).count());
    }
  }
  return samples;
}

}  // namespace

IUS_BENCH(robot_model_vs_kdl) {
  using namespace ius;
  const model::Model model = model::buildModel(context.board);
  model::Data data;
  const model::FrameIndex tcp = model::frameIndex(model, "probe_tcp");
  testing::KdlReference kdl(context.board, "probe_tcp");

  std::mt19937_64 rng(2026);
  std::vector<model::JointVector> configurations;
  for (int i = 0; i < kConfigurations; ++i) {
    configurations.push_back(testing::randomConfiguration(model, rng));
  }

  model::Jacobian jacobian;
  model::Transform pose;
  auto robot_step = [&](const model::JointVector& q) {
    model::forwardKinematics(model, data, q);
    pose = model::framePose(model, data, tcp);
    model::frameJacobian(model, data, tcp, jacobian);
    model::computeGravity(model, data);
    model::computeMassMatrix(model, data);
    bench::doNotOptimize(pose.translation.x() + jacobian(0, 0) + data.mass(0, 0) +
                         data.gravity_torque[1]);
  };
  auto kdl_step = [&](const model::JointVector& q) { kdl.step(q); };

  // Interleave the two so that both see the same machine load.
  std::vector<double> robot_samples, kdl_samples;
  for (int pass = 0; pass < 3; ++pass) {
    auto r = timeEach(configurations, robot_step);
    auto k = timeEach(configurations, kdl_step);
    robot_samples.insert(robot_samples.end(), r.begin(), r.end());
    kdl_samples.insert(kdl_samples.end(), k.begin(), k.end());
  }
  const std::size_t robot_allocations = testing::countAllocations([&] {
    for (const auto& q : configurations) robot_step(q);
  });
  const std::size_t kdl_allocations = testing::countAllocations([&] {
    for (const auto& q : configurations) kdl_step(q);
  });

  const double robot_median = bench::median(robot_samples);
  const double kdl_median = bench::median(kdl_samples);
  bench::report("robot_step_ns_median", robot_median, "ns");
  bench::report("robot_step_ns_p99", bench::percentile(robot_samples, 0.99), "ns");
  bench::report("kdl_step_ns_median", kdl_median, "ns");
  bench::report("robot_vs_kdl_speedup", kdl_median / robot_median, "x");
  bench::report("robot_step_allocs", static_cast<double>(robot_allocations), "count");
  bench::report("kdl_step_allocs_per_step",
                static_cast<double>(kdl_allocations) / kConfigurations, "count");
}
