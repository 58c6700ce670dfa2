// Ultrasound figures on the board's phantom and display size, one core:
//   us_sim_ms_per_frame         median render time of a 120-frame sweep over the dome's top
//                               (probe pressed 3 mm, 0.25 mm per frame, through olive_1,
//                               blueberry_1 and olive_2), goal <= 16.7 (60 frames/s);
//   us_confidence_ms_per_frame  median confidence-map time on the same frames, warm-started
//                               frame to frame, goal <= 33; with its median CG iterations.
#include <chrono>
#include <cstdio>
#include <vector>

#include "bench/bench_registry.hpp"
#include "ultrasound/bmode/bmode_simulator.hpp"
#include "ultrasound/confidence/confidence_map.hpp"
#include "ultrasound/phantom/probe_placement.hpp"

namespace {

using namespace ius;
using Clock = std::chrono::steady_clock;

bool hasSimulation(const board::Board& board) {
  if (board.ultrasound && board.ultrasound->simulation && !board.ultrasound->phantom_file.empty())
    return true;
  std::fprintf(stderr, "board '%s' has no ultrasound simulation: skipped\n", board.name.c_str());
  return false;
}

std::vector<Eigen::Isometry3d> sweep(const ultrasound::Phantom& phantom) {
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < 120; ++k) {
    const double s = -0.015 + 0.00025 * k;
    poses.push_back(ultrasound::probeOnSurface(phantom, s, -0.8 * s, 0.6, 0.003));
  }
  return poses;
}

IUS_BENCH(us_sim_ms_per_frame) {
  if (!hasSimulation(context.board)) return;
  const ultrasound::Phantom phantom = ultrasound::Phantom::fromBoard(context.board);
  ultrasound::BmodeSimulator sim(*context.board.ultrasound, phantom);
  ultrasound::UsImage image;
  const std::vector<Eigen::Isometry3d> poses = sweep(phantom);
  sim.render(poses[0], {}, image);  // sizes the buffers
  std::vector<double> ms;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const auto start = Clock::now();
    sim.render(poses[k], {}, image, k);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    bench::doNotOptimize(image.pixels[image.pixels.size() / 2]);
  }
  bench::report("us_sim_ms_per_frame", bench::median(ms), "ms");
}

IUS_BENCH(us_confidence_ms_per_frame) {
  if (!hasSimulation(context.board)) return;
  const board::Ultrasound& us = *context.board.ultrasound;
  const ultrasound::Phantom phantom = ultrasound::Phantom::fromBoard(context.board);
  ultrasound::BmodeSimulator sim(us, phantom);
  std::vector<ultrasound::UsImage> frames(60);
  const std::vector<Eigen::Isometry3d> poses = sweep(phantom);
  for (std::size_t k = 0; k < frames.size(); ++k) sim.render(poses[2 * k], {}, frames[k], k);
  ultrasound::ConfidenceMap map(us.confidence, us.display.width, us.display.height);
  std::vector<float> confidence;
  map.compute(frames[0], confidence);  // the cold start
  std::vector<double> ms, iterations;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const auto start = Clock::now();
    map.compute(frames[k], confidence);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    iterations.push_back(map.lastIterations());
  }
  bench::report("us_confidence_ms_per_frame", bench::median(ms), "ms");
  bench::report("us_confidence_iterations_median", bench::median(iterations), "iterations");
}

}  // namespace
