// ius-sim: the CAN bus simulator. The MuJoCo plant with the brain dome on the table, behind one
// CiA 402 drive emulator per drive and an ATI F/T emulator on the board's (virtual) buses, all on
// a shared simulated clock that this process owns. `ius-sim --help` lists the options.
// Lockstep: the controller (ius-control --sim-clock NAME) writes the simulated time of each
// cycle it has finished to the clock "<NAME>_done"; before moving past a control-period
// boundary the simulator waits for that cycle, so the whole run is deterministic in simulated
// time and runs as fast as both processes allow (or no faster than the wall clock with
// --realtime). Both sides wait for each other with a short spin, then on the other's clock's
// futex (SharedClock::waitForChange), which the other's set() wakes: microseconds per handover.
// Within a period the sub-steps move the clock without waking anyone; the boundary wakes. The
// phantom mesh is published on the mesh channel, standing in for perception. Losing the controller:
// before its first cycle the simulator waits up to --wait s of wall time (then exits 1). Once it
// has run, a controller that finishes no cycle for
// --controller-timeout s of wall time is taken as gone: the simulator then runs on in real time
// without it (no SYNC, no RPDOs), so the drives' own SYNC-loss reaction (torque off, brake,
// EMCY) plays out on the plant, for --after-loss simulated seconds (or to --duration), and
// exits 0 with the figures of the loss (sim_controller_lost, sim_drive_reaction_s, ...).
// Shared memory: the clocks and virtual buses are created fresh at start and unlinked at every
// exit that runs the process's code (clean end, SIGTERM, SIGINT, an error).
// --candump DIR records every bus as a can-utils log (DIR/<bus>.log) in simulated time.
// --gate: a third shared clock "<NAME>_gate" (created at the start time, i.e. paused at 0 s)
// that an orchestrator moves (src/orchestrator/sim_gate.hpp); the simulator never advances
// from a boundary at or past the gate's value and waits there (on the gate's futex), so commands
// sent while it is paused take effect at a known simulated time. The controller-loss timeout
// does not run while the gate holds the clock (the controller waits for the clock then).
#include <time.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "apps/checks/startup_checks.hpp"
#include "board/board.hpp"
#include "common/board_path.hpp"
#include "common/command_line.hpp"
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
  std::string board;        // default: ius::paths::defaultBoardDir() (never the current directory)
  double duration_s = 0.0;  // simulated; 0: until a signal
  bool realtime = false;
  std::string clock = "ius-sim";
  std::string bus_prefix;
  std::string mesh_shm;  // default "/ius-<board>-mesh"
  bool publish_mesh = true;
  std::string start = "crown";
  double height_m = 0.005;
  double wait_s = 20.0;               // wall time to wait for the controller's first cycle
  double controller_timeout_s = 3.0;  // wall time without a controller cycle: it is gone
  double after_loss_s = 3.0;          // simulated time to run on without the controller
  int sync_loss_periods = 20;
  int controller_heartbeat_node = 0;
  int controller_heartbeat_ms = 0;
  int silence_node = -1;
  double silence_at_s = 0.0;
  bool check = false;  // run the start-up checks, print them, exit
  std::string candump_dir;
  bool gate = false;
};

// nullopt: run with the options; else the exit code (help, bad arguments).
std::optional<int> parseOptions(int argc, char** argv, Options& o) {
  o.board = ius::paths::defaultBoardDir().string();
  CLI::App app{
      "ius-sim: the CAN bus simulator (plant, CiA 402 drive and F/T emulators on the "
      "board's virtual buses, owner of the shared simulated clock)",
      "ius-sim"};
  app.add_option("--board", o.board, "board directory")->capture_default_str();
  app.add_option("--duration", o.duration_s, "simulated seconds to run (0: until a signal)")
      ->check(ius::cli::nonNegativeNumber())
      ->capture_default_str();
  app.add_flag("--realtime", o.realtime, "no faster than the wall clock");
  app.add_option("--clock", o.clock, "shared clock name (the controller's --sim-clock)")
      ->capture_default_str();
  app.add_option("--bus-prefix", o.bus_prefix, "prepended to each virtual bus name");
  app.add_option("--mesh-shm", o.mesh_shm, "mesh channel (default /ius-<board>-mesh)");
  app.add_flag_callback(
      "--no-mesh", [&o] { o.publish_mesh = false; }, "do not publish the phantom mesh");
  app.add_option("--start", o.start, "start posture")
      ->check(CLI::IsMember({"crown", "posture"}))
      ->capture_default_str();
  app.add_option("--height", o.height_m, "probe height above the crown at start (m)")
      ->capture_default_str();
  app.add_option("--wait", o.wait_s, "wall seconds to wait for the controller's first cycle")
      ->check(ius::cli::positiveNumber())
      ->capture_default_str();
  app.add_option("--controller-timeout", o.controller_timeout_s,
                 "wall seconds without a controller cycle after which it is gone and the "
                 "simulator runs on in real time without it")
      ->check(ius::cli::positiveNumber())
      ->capture_default_str();
  app.add_option("--after-loss", o.after_loss_s,
                 "simulated seconds to run on after the controller is gone")
      ->check(ius::cli::nonNegativeNumber())
      ->capture_default_str();
  app.add_option("--sync-loss-periods", o.sync_loss_periods,
                 "control periods without SYNC after which an enabled drive faults")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--controller-heartbeat-node", o.controller_heartbeat_node,
                 "node id of the controller's heartbeat the drives consume (0x1016; 0: none)")
      ->check(CLI::Range(0, 127))
      ->capture_default_str();
  app.add_option("--controller-heartbeat-ms", o.controller_heartbeat_ms,
                 "consumer heartbeat time of the drives (ms)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  auto* silence_node = app.add_option("--silence-node", o.silence_node,
                                      "node id of a drive that goes silent at --silence-at")
                           ->check(CLI::Range(1, 127));
  app.add_option("--silence-at", o.silence_at_s, "simulated time the node goes silent (s)")
      ->check(ius::cli::nonNegativeNumber())
      ->needs(silence_node);
  app.add_flag("--check", o.check,
               "run every start-up check (board, model, bus load), print each and exit: 0 if "
               "none failed, else 1");
  app.add_option("--candump", o.candump_dir,
                 "record every CAN bus to DIR/<bus>.log (can-utils candump format)");
  app.add_flag("--gate", o.gate,
               "create the clock '<clock>_gate' (paused at 0 s) and never advance the clock from a "
               "boundary at or past its value: an orchestrator opens it");
  return ius::cli::parse(app, argc, argv);
}

std::int64_t wallNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// Waiting for the controller or the gate: a spin this long, then futex sleeps this long at most
// (each wait re-checks the stop flag and the loss bounds).
constexpr double kSpinS = 20e-6;
constexpr std::int64_t kSleepBoundNs = 1'000'000;

void sleepNs(std::int64_t ns) {
  timespec ts{static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)};
  nanosleep(&ts, nullptr);
}

// Removes this run's clocks and virtual buses when the run ends, however it ends (the
// controller keeps its mappings; a later run creates fresh ones).
class SharedMemoryCleanup {
 public:
  SharedMemoryCleanup(std::string clock, std::vector<std::string> buses)
      : clock_(std::move(clock)), buses_(std::move(buses)) {
    unlinkAll();  // nothing left over from an earlier (killed) run
  }
  ~SharedMemoryCleanup() { unlinkAll(); }
  SharedMemoryCleanup(const SharedMemoryCleanup&) = delete;
  SharedMemoryCleanup& operator=(const SharedMemoryCleanup&) = delete;

 private:
  void unlinkAll() const {
    for (const std::string& bus : buses_) ius::can::VirtualBusPort::unlink(bus);
    ius::can::SharedClock::unlink(clock_);
    ius::can::SharedClock::unlink(clock_ + "_done");
    ius::can::SharedClock::unlink(clock_ + "_gate");
  }
  std::string clock_;
  std::vector<std::string> buses_;
};

// What the run saw of the controller's loss, for the figures.
struct LossRecord {
  bool lost = false;
  std::int64_t last_cycle_ns = 0;  // the last cycle the controller finished
  Eigen::Vector3d probe_at_loss = Eigen::Vector3d::Zero();
  double force_at_loss_n = 0.0;
  double force_max_after_n = 0.0;
  double drift_max_m = 0.0;
};

int run(const Options& o) {
  using namespace ius;
  // The same checks as --check, before anything is created: any FAIL refuses the start.
  const std::vector<apps::StartupCheck> checks =
      apps::runStartupChecks(o.board, apps::ProcessKind::kSim);
  if (!apps::startupChecksPassed(checks)) {
    std::fprintf(stderr, "ius-sim: a start-up check failed, not starting:\n");
    apps::printStartupChecks(checks, stderr);
    return 1;
  }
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
  options.sync_loss_periods = o.sync_loss_periods;
  options.controller_heartbeat_node = o.controller_heartbeat_node;
  options.controller_heartbeat_ms = o.controller_heartbeat_ms;
  options.candump_dir = o.candump_dir;
  options.start_q = o.start == "crown" ? sim::postureAboveSurface(robot, *built.model, scene.crown,
                                                                  o.height_m, posture)
                                       : posture;

  std::vector<std::string> bus_names;
  for (const board::Bus& bus : board.buses) {
    if (bus.driver == board::BusDriver::kVirtual) {
      bus_names.push_back(sim::virtualBusName(bus, o.bus_prefix));
    }
  }
  const SharedMemoryCleanup cleanup(o.clock, bus_names);
  can::SharedClock done(o.clock + "_done", -1);
  // Created before the clock: whoever sees the clock can attach to the gate too.
  std::unique_ptr<can::SharedClock> gate;
  if (o.gate) gate = std::make_unique<can::SharedClock>(o.clock + "_gate", kStartNs);
  can::SharedClock clock(o.clock, kStartNs);
  sim::BusSimulator simulator(
      board, clock, [&clock](std::int64_t t) { clock.setWithoutWake(t); }, options);

  std::unique_ptr<ipc::MeshWriter> mesh_writer;
  if (o.publish_mesh) {
    const std::string shm = o.mesh_shm.empty() ? "/ius-" + board.name + "-mesh" : o.mesh_shm;
    mesh_writer = std::make_unique<ipc::MeshWriter>(shm);
    if (const auto error = mesh_writer->publish(scene.mesh)) {
      throw std::runtime_error("mesh channel '" + shm + "': " + *error);
    }
  }
  std::fprintf(
      stderr, "ius-sim: board %s, %.0f Hz, clock '%s', phantom crown (%.4f %.4f %.4f), %s\n",
      board.name.c_str(), board.control.rate_hz, o.clock.c_str(), scene.crown.x(), scene.crown.y(),
      scene.crown.z(), o.gate ? "gated" : (o.realtime ? "realtime" : "as fast as lockstep"));
  std::fprintf(stdout, "ready\n");
  std::fflush(stdout);

  const auto seconds = [&](std::int64_t t) { return static_cast<double>(t - kStartNs) * 1e-9; };
  const std::int64_t wall_start = wallNowNs();
  // The wall clock is followed from this anchor (sim time, wall time): the start with
  // --realtime, the controller's loss without it.
  std::int64_t anchor_sim_ns = kStartNs, anchor_wall_ns = wall_start;
  std::int64_t cycles = 0;
  // Where the wall time goes: waiting (controller, gate) and simulating a period.
  std::int64_t wall_waiting_ns = 0, wall_advancing_ns = 0;
  bool silenced = false;
  int status = 0;
  LossRecord loss;
  while (!g_stop.load()) {
    const std::int64_t t = clock.nowNs();
    if (o.duration_s > 0 && seconds(t) >= o.duration_s) break;
    if (loss.lost && t - loss.last_cycle_ns >= static_cast<std::int64_t>(o.after_loss_s * 1e9)) {
      break;
    }
    // Lockstep: the controller must have finished its cycle at this boundary.
    const std::int64_t wait_start = wallNowNs();
    for (;;) {
      const std::uint32_t seen = done.changes();  // before the check: no change is missed
      if (loss.lost || done.nowNs() >= t || g_stop.load()) break;
      const bool started = done.nowNs() >= 0;
      const double waited_s = static_cast<double>(wallNowNs() - wait_start) * 1e-9;
      if (!started && waited_s > o.wait_s) {
        std::fprintf(stderr, "ius-sim: no controller cycle at t=%.3f s within %.1f s wall\n",
                     seconds(t), o.wait_s);
        g_stop.store(true);
        status = 1;
        break;
      }
      if (started && waited_s > o.controller_timeout_s) {
        loss.lost = true;
        loss.last_cycle_ns = done.nowNs();
        const sim::PlantState& s = simulator.plant().state();
        loss.probe_at_loss = s.probe_tcp.translation();
        loss.force_at_loss_n = s.contact.force.norm();
        anchor_sim_ns = t;
        anchor_wall_ns = wallNowNs();
        std::fprintf(stderr,
                     "ius-sim: the controller finished no cycle for %.1f s of wall time (last at "
                     "t=%.3f s): running on in real time without it for %.1f s\n",
                     o.controller_timeout_s, seconds(loss.last_cycle_ns), o.after_loss_s);
        break;
      }
      // A short spin (the controller's step is often that short), then the done clock's futex.
      if (waited_s < kSpinS) continue;
      done.waitForChange(seen, kSleepBoundNs);
    }
    if (g_stop.load()) break;
    // The orchestrator's gate: this boundary's cycle has run; go on only while short of it.
    while (gate && !loss.lost && !g_stop.load()) {
      const std::uint32_t seen = gate->changes();
      if (clock.nowNs() < gate->nowNs()) break;
      gate->waitForChange(seen, kSleepBoundNs);
    }
    if (g_stop.load()) break;
    if (o.silence_node >= 0 && !silenced && seconds(t) >= o.silence_at_s) {
      for (int i = 0; i < simulator.driveCount(); ++i) {
        if (board.drives[i].node_id == o.silence_node) simulator.drive(i).setSilent(true);
      }
      silenced = true;
    }
    const std::int64_t advance_start = wallNowNs();
    wall_waiting_ns += advance_start - wait_start;
    simulator.advance(period_ns);
    clock.set(clock.nowNs());  // the boundary: wakes the controller (sub-steps do not)
    wall_advancing_ns += wallNowNs() - advance_start;
    ++cycles;
    if (loss.lost) {
      const sim::PlantState& s = simulator.plant().state();
      loss.force_max_after_n = std::max(loss.force_max_after_n, s.contact.force.norm());
      loss.drift_max_m =
          std::max(loss.drift_max_m, (s.probe_tcp.translation() - loss.probe_at_loss).norm());
    }
    if (o.realtime || loss.lost) {
      const std::int64_t due = anchor_wall_ns + (clock.nowNs() - anchor_sim_ns);
      const std::int64_t ahead = due - wallNowNs();
      if (ahead > 0) sleepNs(ahead);
    }
  }
  const double wall_s = static_cast<double>(wallNowNs() - wall_start) * 1e-9;
  const sim::PlantState& s = simulator.plant().state();
  std::printf("sim_cycles %lld count\nsim_time_s %.3f s\nsim_wall_s %.3f s\n",
              static_cast<long long>(cycles), static_cast<double>(cycles) * period_ns * 1e-9,
              wall_s);
  std::printf("sim_wall_waiting_s %.3f s\nsim_wall_advancing_s %.3f s\n",
              static_cast<double>(wall_waiting_ns) * 1e-9,
              static_cast<double>(wall_advancing_ns) * 1e-9);
  std::printf("sim_contact_force_n %.4f N\nsim_brakes %d\n", s.contact.force.norm(),
              simulator.plant().brakesEngaged() ? 1 : 0);
  std::printf("sim_controller_lost %d\n", loss.lost ? 1 : 0);
  if (loss.lost) {
    std::printf("sim_controller_lost_at_s %.4f s\n", seconds(loss.last_cycle_ns));
    const std::int64_t braked = simulator.brakesEngagedAtNs();
    if (braked >= 0 && simulator.plant().brakesEngaged()) {
      std::printf(
          "sim_drive_reaction_s %.4f s\n",
          static_cast<double>(std::max<std::int64_t>(0, braked - loss.last_cycle_ns)) * 1e-9);
    }
    int faulted = 0;
    for (int i = 0; i < simulator.driveCount(); ++i) {
      const auto& drive = simulator.drive(i);
      if (drive.commLoss() != emulators::CommLoss::kNone) ++faulted;
    }
    std::printf("sim_drives_lost_master %d count\n", faulted);
    for (int i = 0; i < simulator.driveCount(); ++i) {
      const auto& drive = simulator.drive(i);
      if (drive.commLoss() == emulators::CommLoss::kNone) continue;
      std::printf("sim_drive_loss node %d cause %s detected_s %.4f emcy 0x%04X\n",
                  board.drives[i].node_id,
                  drive.commLoss() == emulators::CommLoss::kSync ? "sync" : "heartbeat",
                  seconds(drive.commLossAtNs()), drive.lastEmcyCode());
    }
    std::printf("sim_contact_force_at_loss_n %.4f N\n", loss.force_at_loss_n);
    std::printf("sim_contact_force_max_after_loss_n %.4f N\n", loss.force_max_after_n);
    std::printf("sim_probe_drift_after_loss_m %.6f m\n",
                (s.probe_tcp.translation() - loss.probe_at_loss).norm());
    std::printf("sim_probe_drift_max_after_loss_m %.6f m\n", loss.drift_max_m);
  }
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
  Options options;
  if (const auto exit = parseOptions(argc, argv, options)) return *exit;
  if (options.check) {
    try {
      return ius::apps::printStartupChecks(
          ius::apps::runStartupChecks(options.board, ius::apps::ProcessKind::kSim), stdout);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "ius-sim: --check: %s\n", error.what());
      return 1;
    }
  }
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
