#include "ultrasound/bmode/simulated_sweep.hpp"

#include <algorithm>
#include <cmath>

#include "ultrasound/bmode/coupled_crop.hpp"
#include "ultrasound/phantom/probe_placement.hpp"

namespace ius::ultrasound {

Eigen::Isometry3d probeTImage(const board::UsProbe& probe) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = board::rotationFromRpy(probe.probe_T_image.rpy);
  t.translation() = probe.probe_T_image.xyz;
  return t;
}

std::vector<TrackedUsFrame> simulateRasterSweep(BmodeSimulator& simulator, const Phantom& phantom,
                                                const board::UsProbe& probe,
                                                const RasterSweepSpec& spec) {
  const Eigen::Isometry3d probe_T_image = probeTImage(probe);
  const int steps = static_cast<int>(std::floor((spec.y_to_m - spec.y_from_m) / spec.step_m)) + 1;
  std::vector<TrackedUsFrame> frames;
  frames.reserve(spec.pass_x_m.size() * steps);
  std::vector<double> coupling;
  UsImage image;
  double time = 0.0;
  std::uint64_t index = 0;
  for (std::size_t pass = 0; pass < spec.pass_x_m.size(); ++pass) {
    for (int k = 0; k < steps; ++k) {
      const int along = pass % 2 == 0 ? k : steps - 1 - k;
      const double y = spec.y_from_m + along * spec.step_m;
      const Eigen::Isometry3d phantom_T_probe =
          probeOnSurface(phantom, spec.pass_x_m[pass], y, 0.0, spec.press_m);
      time += spec.step_m / spec.speed_m_s;
      ++index;
      if (!phantom_T_probe.matrix().allFinite()) continue;  // off the dome's footprint
      simulator.couplingFromPhantom(phantom_T_probe, coupling);
      const LineRun run = widestCoupledRun(coupling);
      if (run.count < spec.min_coupled_lines) continue;
      simulator.render(phantom_T_probe, coupling, image, index);
      TrackedUsFrame frame;
      frame.timestamp_s = time;
      frame.base_T_image = phantom.baseTPhantom() * phantom_T_probe * probe_T_image;
      cropToLines(image, simulator, run, frame);
      frames.push_back(std::move(frame));
    }
  }
  return frames;
}

}  // namespace ius::ultrasound
