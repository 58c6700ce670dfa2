// lockstep_sim_* (issue 13 item 5): the thread CPU time of one control period of ius-sim's own
// work, without a controller (the drives hold their brakes): BusSimulator::advance over the
// period (emulator polls every 25 us, two plant steps), and the plant's step alone with and
// without the tissue (the probe 5 mm above the dome's crown, as ius-sim starts). CPU time, not
// wall time, so the figures hold on a loaded machine.
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench_registry.hpp"
#include "control/model/model_builder.hpp"
#include "control/surface/surface_model.hpp"
#include "drivers/can/clock.hpp"
#include "drivers/can/virtual_bus.hpp"
#include "sim/bus_sim/bus_simulator.hpp"
#include "sim/bus_sim/phantom_scene.hpp"
#include "sim/plant/mesh_tissue.hpp"

namespace {

double threadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

template <typename Work>
double medianUs(int repetitions, Work&& work) {
  std::vector<double> samples;
  samples.reserve(static_cast<std::size_t>(repetitions));
  for (int i = 0; i < repetitions; ++i) {
    const double start = threadCpuUs();
    work();
    samples.push_back(threadCpuUs() - start);
  }
  return ius::bench::median(samples);
}

}  // namespace

IUS_BENCH(lockstep_sim_period) {
  using namespace ius;
  const board::Board& board = context.board;
  const sim::PhantomScene scene = sim::makeDomeScene(sim::defaultBaseTPhantom());
  surface::SurfaceBuildParams build;
  build.chart.origin = scene.crown;
  build.chart.s1_direction = Eigen::Vector3d::UnitX();
  build.chart.focus_radius = 0.04;
  const surface::SurfaceBuildResult built = surface::buildSurfaceModel(scene.mesh, build);
  if (!built.ok()) {
    std::fprintf(stderr, "# lockstep_sim_period: %s\n", built.error.c_str());
    return;
  }
  sim::MeshTissue tissue(built.model);
  const model::Model robot = model::buildModel(board);
  model::JointVector posture;
  for (int i = 0; i < 7; ++i) posture[i] = board.gains.nullspace.posture[i];
  const model::JointVector start_q =
      sim::postureAboveSurface(robot, *built.model, scene.crown, 0.005, posture);
  const auto period_ns = static_cast<std::int64_t>(1e9 / board.control.rate_hz + 0.5);

  {
    const std::string prefix = "bsp" + std::to_string(::getpid()) + "_";
    can::ManualClock clock(can::kNsPerS);
    sim::BusSimOptions options;
    options.bus_prefix = prefix;
    options.tissue = &tissue;
    options.start_q = start_q;
    {
      sim::BusSimulator simulator(
          board, clock, [&clock](std::int64_t t) { clock.set(t); }, options);
      simulator.advance(100 * period_ns);  // warm-up
      ius::bench::report("lockstep_sim_advance_period_us",
                         medianUs(2000, [&] { simulator.advance(period_ns); }), "us");
    }
    for (const board::Bus& bus : board.buses) {
      can::VirtualBusPort::unlink(sim::virtualBusName(bus, prefix));
    }
  }
  for (const bool with_tissue : {true, false}) {
    sim::Plant plant(board);
    plant.reset(start_q);
    plant.setTissue(with_tissue ? &tissue : nullptr);
    plant.setBrakes(true);
    const double dt = plant.timestep();
    for (int i = 0; i < 100; ++i) plant.step(dt);
    ius::bench::report(with_tissue ? "lockstep_plant_step_us" : "lockstep_plant_step_no_tissue_us",
                       medianUs(4000, [&] { plant.step(dt); }), "us");
  }
}
