// ius-sim: the CAN bus simulator. The MuJoCo plant with the brain dome on the table, behind one
// CiA 402 drive emulator per drive and an ATI F/T emulator on the board's (virtual) buses, all on
// a shared simulated clock that this process owns.
//   ius-sim [--board DIR] [--duration S] [--realtime] [--clock NAME] [--bus-prefix P]
//           [--mesh-shm NAME] [--no-mesh] [--start crown|posture] [--height M] [--wait S]
//           [--silence-node N --silence-at S]
// Lockstep: the controller (ius-control --sim-clock NAME) writes the simulated time of each
// cycle it has finished to the clock "<NAME>_done"; before moving past a control-period
// boundary the simulator waits for that cycle, so the whole run is deterministic in simulated
// time and runs as fast as both processes allow (or no faster than the wall clock with
// --realtime). The phantom mesh is published on the mesh channel, standing in for perception.
#include <time.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"
#include "control/surface/surface_model.hpp"
#include "drivers/can/shared_clock.hpp"
#include "drivers/can/virtual_bus.hpp"
#include "ipc/mesh_channel.hpp"
#include "sim/bus_sim/bus_simulator.hpp"
#include "sim/bus_sim/phantom_scene.hpp"
#include "sim/plant/mesh_tissue.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) {
  g_stop.store(true);
}

struct Options {
  std::string board = "boards/sim";
  double duration_s = 0.0;  // simulated; 0: until a signal
  bool realtime = false;
  std::string clock = "ius-sim";
  std::string bus_prefix;
  std::string mesh_shm;  // default "/ius-<board>-mesh"
  bool publish_mesh = true;
  std::string start = "crown";
  double height_m = 0.005;
  double wait_s = 20.0;  // wall time to wait for the controller's next cycle
  int silence_node = -1;
  double silence_at_s = 0.0;
};

[[noreturn]] void usage(const char* program) {
  std::fprintf(stderr,
               "usage: %s [--board DIR] [--duration S] [--realtime] [--clock NAME] "
               "[--bus-prefix P] [--mesh-shm NAME] [--no-mesh] [--start crown|posture] "
               "[--height M] [--wait S] [--silence-node N --silence-at S]\n",
               program);
  std::exit(2);
}

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(argv[0]);
      return argv[++i];
    };
    if (arg == "--board")
      o.board = value();
    else if (arg == "--duration")
      o.duration_s = std::atof(value().c_str());
    else if (arg == "--realtime")
      o.realtime = true;
    else if (arg == "--clock")
      o.clock = value();
    else if (arg == "--bus-prefix")
      o.bus_prefix = value();
    else if (arg == "--mesh-shm")
      o.mesh_shm = value();
    else if (arg == "--no-mesh")
      o.publish_mesh = false;
    else if (arg == "--start")
      o.start = value();
    else if (arg == "--height")
      o.height_m = std::atof(value().c_str());
    else if (arg == "--wait")
      o.wait_s = std::atof(value().c_str());
    else if (arg == "--silence-node")
      o.silence_node = std::atoi(value().c_str());
    else if (arg == "--silence-at")
      o.silence_at_s = std::atof(value().c_str());
    else
      usage(argv[0]);
  }
  if (o.start != "crown" && o.start != "posture") {
    std::fprintf(stderr, "ius-sim: --start '%s' is not crown or posture\n", o.start.c_str());
    std::exit(2);
  }
  return o;
}

std::int64_t wallNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleepNs(std::int64_t ns) {
  timespec ts{static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)};
  nanosleep(&ts, nullptr);
}

int run(const Options& o) {
  using namespace ius;
  const board::Board board = board::loadBoard(o.board);
  const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / board.control.rate_hz + 0.5);
  constexpr std::int64_t kStartNs = can::kNsPerS;  // time 0 would read as "never" in stamps

  // The scene: the dome where perception puts it, the probe above its crown.
  const sim::PhantomScene scene = sim::makeDomeScene(sim::defaultBaseTPhantom());
  surface::SurfaceBuildParams build;
  build.chart.origin = scene.crown;
  build.chart.s1_direction = Eigen::Vector3d::UnitX();
  build.chart.focus_radius = 0.04;
  const surface::SurfaceBuildResult built = surface::buildSurfaceModel(scene.mesh, build);
  if (!built.ok()) throw std::runtime_error("phantom surface: " + built.error);
  sim::MeshTissue tissue(built.model);

  const model::Model robot = model::buildModel(board);
  model::JointVector posture;
  for (int i = 0; i < 7; ++i) posture[i] = board.gains.nullspace.posture[i];
  sim::BusSimOptions options;
  options.bus_prefix = o.bus_prefix;
  options.tissue = &tissue;
  options.start_q = o.start == "crown" ? sim::postureAboveSurface(robot, *built.model, scene.crown,
                                                                  o.height_m, posture)
                                       : posture;

  // Fresh buses and clocks: nothing left over from an earlier run.
  for (const board::Bus& bus : board.buses) {
    if (bus.driver == board::BusDriver::kVirtual) {
      can::VirtualBusPort::unlink(sim::virtualBusName(bus, o.bus_prefix));
    }
  }
  can::SharedClock::unlink(o.clock);
  can::SharedClock::unlink(o.clock + "_done");
  can::SharedClock done(o.clock + "_done", -1);
  can::SharedClock clock(o.clock, kStartNs);
  sim::BusSimulator simulator(
      board, clock, [&clock](std::int64_t t) { clock.set(t); }, options);

  std::unique_ptr<ipc::MeshWriter> mesh_writer;
  if (o.publish_mesh) {
    const std::string shm = o.mesh_shm.empty() ? "/ius-" + board.name + "-mesh" : o.mesh_shm;
    mesh_writer = std::make_unique<ipc::MeshWriter>(shm);
    if (const auto error = mesh_writer->publish(scene.mesh)) {
      throw std::runtime_error("mesh channel '" + shm + "': " + *error);
    }
  }
  std::fprintf(stderr,
               "ius-sim: board %s, %.0f Hz, clock '%s', phantom crown (%.4f %.4f %.4f), %s\n",
               board.name.c_str(), board.control.rate_hz, o.clock.c_str(), scene.crown.x(),
               scene.crown.y(), scene.crown.z(), o.realtime ? "realtime" : "as fast as lockstep");
  std::fprintf(stdout, "ready\n");
  std::fflush(stdout);

  const std::int64_t wall_start = wallNowNs();
  std::int64_t cycles = 0;
  bool silenced = false;
  int status = 0;
  while (!g_stop.load()) {
    const std::int64_t t = clock.nowNs();
    if (o.duration_s > 0 && static_cast<double>(t - kStartNs) * 1e-9 >= o.duration_s) break;
    // Lockstep: the controller must have finished its cycle at this boundary.
    const std::int64_t wait_start = wallNowNs();
    while (done.nowNs() < t && !g_stop.load()) {
      if (static_cast<double>(wallNowNs() - wait_start) * 1e-9 > o.wait_s) {
        std::fprintf(stderr, "ius-sim: no controller cycle at t=%.3f s within %.1f s wall\n",
                     static_cast<double>(t - kStartNs) * 1e-9, o.wait_s);
        g_stop.store(true);
        status = 1;
        break;
      }
      sleepNs(10000);
    }
    if (g_stop.load()) break;
    if (o.silence_node >= 0 && !silenced &&
        static_cast<double>(t - kStartNs) * 1e-9 >= o.silence_at_s) {
      for (int i = 0; i < simulator.driveCount(); ++i) {
        if (board.drives[i].node_id == o.silence_node) simulator.drive(i).setSilent(true);
      }
      silenced = true;
    }
    simulator.advance(period_ns);
    ++cycles;
    if (o.realtime) {
      const std::int64_t due = wall_start + (clock.nowNs() - kStartNs);
      const std::int64_t ahead = due - wallNowNs();
      if (ahead > 0) sleepNs(ahead);
    }
  }
  const double wall_s = static_cast<double>(wallNowNs() - wall_start) * 1e-9;
  const sim::PlantState& s = simulator.plant().state();
  std::printf("sim_cycles %lld count\nsim_time_s %.3f s\nsim_wall_s %.3f s\n",
              static_cast<long long>(cycles), static_cast<double>(cycles) * period_ns * 1e-9,
              wall_s);
  std::printf("sim_contact_force_n %.4f N\nsim_brakes %d\n", s.contact.force.norm(),
              simulator.plant().brakesEngaged() ? 1 : 0);
  std::printf("sim_q");
  for (int i = 0; i < 7; ++i) std::printf(" %.5f", s.q_true[i]);
  std::printf("\nsim_q_start");
  for (int i = 0; i < 7; ++i) std::printf(" %.5f", options.start_q[i]);
  std::printf("\n");
  std::fflush(stdout);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parseOptions(argc, argv);
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  try {
    return run(options);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ius-sim: %s\n", error.what());
    return 1;
  }
}
