// ius-control: the RT control process (ius-control --help lists the options).
//   ius-control [--board DIR] [--socket PATH] [--sim-clock NAME] [--no-rt] ...
//   ius-control --check [--board DIR]
// Runs the start-up checks (any FAIL refuses the start), locks memory, brings the buses up with
// the drives disabled, starts the non-RT threads (command socket, mesh ingest, logger drain) and
// the RT thread on the board's CPU and priority. The controller starts latched `restarted`: the
// operator's reset enables the drives (docs/safety-concept.md). A signal or the end of --duration
// runs the category-1 stop before the loop ends; then the nodes are put into NMT
// Pre-operational (the drives stay disabled, their PDOs stop) and the statistics are printed
// and exported. --candump DIR records every bus as a can-utils log (DIR/<bus>.log).
// --telemetry DIR writes DIR/telemetry.csv (every --telemetry-every cycles) and
// DIR/safety_events.csv from the RT loop through lock-free rings (telemetry_writer.hpp); t_s is
// the loop's clock since this process's first cycle (ius-sim's simulated time in lockstep).
// Against a gated ius-sim (ius-sim --gate, an orchestrator pausing the clock) pass a long
// --sim-lost-after: a clock paused at the gate is not a lost simulator.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "apps/checks/startup_checks.hpp"
#include "apps/control/can_robot_io.hpp"
#include "apps/control/control_loop.hpp"
#include "apps/control/ft_tare_store.hpp"
#include "apps/control/mesh_distance.hpp"
#include "apps/control/mesh_ingest.hpp"
#include "apps/control/shared_clock_trigger.hpp"
#include "apps/control/surface_swap.hpp"
#include "apps/control/telemetry_writer.hpp"
#include "board/board.hpp"
#include "common/board_path.hpp"
#include "common/command_line.hpp"
#include "control/runtime/command_parser.hpp"
#include "control/runtime/command_result.hpp"
#include "control/runtime/command_server.hpp"
#include "control/runtime/rt_check.hpp"
#include "control/runtime/rt_thread.hpp"
#include "control/runtime/socket_access.hpp"
#include "control/runtime/stop_channel.hpp"
#include "control/surface/board_build_params.hpp"
#include "control/surface/surface_model.hpp"
#include "control/surface/surface_slot.hpp"
#include "drivers/can/shared_clock.hpp"

namespace {

// SIGTERM / SIGINT: the main thread runs the category-1 stop, then ends the RT loop.
std::atomic<int> g_signal{0};
extern "C" void onSignal(int signal_number) {
  g_signal.store(signal_number);
}

struct Options {
  std::string board = ius::paths::defaultBoardDir().string();
  bool check = false;
  bool rt = true;
  double duration_s = 0.0;  // 0: until a signal
  std::string socket = ius::runtime::defaultCommandSocketPath().string();
  std::string socket_group;  // "" = the process's group
  std::string log = "ius-control-rt.log";
  std::string stats = "ius-control-stats.txt";
  std::string state_shm;  // default "/ius-<board>-state"
  std::string mesh_shm;   // default "/ius-<board>-mesh"
  std::string sim_clock;  // ius-sim's shared clock: lockstep on simulated time
  std::string bus_prefix;
  std::string io;  // "can" or "none"; default: can with --sim-clock or on hardware
  std::string tare_file = "ius-control-ft-tare.txt";
  double log_max_mb = 64.0;  // the RT log rotates at this size
  int log_keep = 8;          // rotated logs kept
  double tare_max_age_s = 3600.0;
  std::string candump_dir;  // record every bus there
  std::string telemetry_dir;
  int telemetry_every = 1;
  double sim_lost_after_s = ius::apps::SharedClockTrigger::kDefaultLostAfterS;
  double ack_timeout_s = 2.0;  // wall s for the RT loop's answer to a command
};

std::optional<int> parseOptions(int argc, char** argv, Options& options) {
  CLI::App app{"ius-control: the RT control process (operator commands on a Unix socket)",
               "ius-control"};
  app.add_option("--board", options.board, "board directory")->capture_default_str();
  app.add_flag("--check,--check-rt", options.check,
               "run every start-up check (board, URDF model, bus load, rt_cpu, RT set-up), "
               "print each and exit non-zero on any failure");
  app.add_option("--duration", options.duration_s, "run for S seconds (0: until a signal)")
      ->check(ius::cli::nonNegativeNumber());
  app.add_option("--socket", options.socket, "command socket path")->capture_default_str();
  app.add_option("--socket-group", options.socket_group,
                 "group allowed on the command socket (name or gid; default: the process's)");
  app.add_option("--log", options.log, "RT log file")->capture_default_str();
  app.add_option("--log-max-mb", options.log_max_mb, "rotate the RT log at this size (0: never)")
      ->check(ius::cli::nonNegativeNumber())
      ->capture_default_str();
  app.add_option("--log-keep", options.log_keep, "rotated RT logs kept")
      ->check(ius::cli::nonNegativeNumber())
      ->capture_default_str();
  app.add_option("--stats", options.stats, "cycle statistics file")->capture_default_str();
  app.add_option("--state-shm", options.state_shm,
                 "robot-state channel (default /ius-<board>-state)");
  app.add_option("--mesh-shm", options.mesh_shm, "mesh channel (default /ius-<board>-mesh)");
  bool no_rt = false;
  app.add_flag("--no-rt", no_rt, "an ordinary thread: no SCHED_FIFO, CPU pinning or mlockall");
  app.add_option("--sim-clock", options.sim_clock, "lockstep on ius-sim's shared clock NAME");
  app.add_option("--bus-prefix", options.bus_prefix, "virtual bus name prefix");
  app.add_option("--io", options.io, "robot I/O (default: can with --sim-clock or on hardware)")
      ->check(CLI::IsMember({"can", "none"}));
  app.add_option("--tare-file", options.tare_file, "where a verified F/T tare is kept")
      ->capture_default_str();
  app.add_option("--tare-max-age", options.tare_max_age_s, "oldest stored tare used, s")
      ->check(ius::cli::nonNegativeNumber())
      ->capture_default_str();
  app.add_option("--candump", options.candump_dir,
                 "record every CAN bus to DIR/<bus>.log (can-utils candump format)");
  app.add_option("--telemetry", options.telemetry_dir,
                 "write DIR/telemetry.csv and DIR/safety_events.csv (the run folder's columns)");
  app.add_option("--telemetry-every", options.telemetry_every,
                 "one telemetry row every N control cycles")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--sim-lost-after", options.sim_lost_after_s,
                 "wall seconds the simulator's clock may stand still before it counts as lost "
                 "(long against a gated ius-sim)")
      ->check(ius::cli::positiveNumber())
      ->capture_default_str();
  app.add_option("--ack-timeout", options.ack_timeout_s,
                 "wall seconds a command waits for the RT loop's answer (long against a gated "
                 "ius-sim, whose clock runs only as the orchestrator lets it)")
      ->check(ius::cli::positiveNumber())
      ->capture_default_str();
  if (const auto exit_code = ius::cli::parse(app, argc, argv)) return exit_code;
  options.rt = !no_rt;
  return std::nullopt;
}

// queued: commands the server has put into the RT queue; stops: stop requests made so far;
// meshes: meshes swapped into the RT loop's surface slot.
std::string describeStatus(const ius::apps::ControlLoopStatus& s, std::uint64_t queued,
                           std::uint64_t stops, std::uint64_t meshes) {
  using namespace ius;
  const auto state = static_cast<safety::SafetyState>(s.safety_state.load());
  return std::string("mode=") +
         runtime::toString(static_cast<runtime::CommandType>(s.mode.load())) +
         " cycle=" + std::to_string(s.cycle.load()) +
         " last_command=" + std::to_string(s.last_command.load()) +
         " io=" + (s.io_attached.load() ? "attached" : "none") +
         " state=" + (s.restarted.load() ? "restarted" : safety::toString(state)) +
         " safety=" + safety::toString(state) +
         " drives=" + (s.drives_enabled.load() ? "enabled" : "disabled") +
         " torque=" + (s.torque_on.load() ? "on" : "off") +
         " tare=" + core::toString(static_cast<core::TareState>(s.tare.load())) +
         " force=" + std::to_string(s.normal_force_n.load()) + " queued=" + std::to_string(queued) +
         " setpoints=" + std::to_string(s.pending_waypoints.load()) +
         " results=" + std::to_string(s.results_sent.load()) + " stops=" + std::to_string(stops) +
         " meshes=" + std::to_string(meshes);
}

struct ShutdownStop {
  bool torque_off = false;
  double wall_s = 0.0;
};

// Requests the operator stop and waits until the loop reports torque off (the monitor's
// braking phase is stop1_duration_s of the loop's clock; allow for a slower simulated clock).
ShutdownStop runCategory1Stop(ius::runtime::StopChannel& stop,
                              const ius::apps::ControlLoopStatus& status, double stop1_duration_s) {
  const std::int64_t start = ius::runtime::monotonicNowNs();
  stop.request();
  const double timeout_s = 10.0 * stop1_duration_s + 2.0;
  ShutdownStop result;
  while (true) {
    result.wall_s = static_cast<double>(ius::runtime::monotonicNowNs() - start) * 1e-9;
    if (!status.torque_on.load() || status.trigger_lost.load()) {
      result.torque_off = !status.torque_on.load();
      return result;
    }
    if (result.wall_s > timeout_s) return result;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

int run(const Options& options, const ius::board::Board& board) {
  using namespace ius;
  using namespace ius::apps;
  int exit_code = 0;
  const std::string state_shm =
      options.state_shm.empty() ? "/ius-" + board.name + "-state" : options.state_shm;
  const std::string mesh_shm =
      options.mesh_shm.empty() ? "/ius-" + board.name + "-mesh" : options.mesh_shm;
  const auto period_ns = static_cast<std::int64_t>(1e9 / board.control.rate_hz + 0.5);

  if (options.rt) {
    const std::string warning = runtime::lockProcessMemory();
    if (!warning.empty()) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  }
  runtime::SpscRing<runtime::Command> commands(64);
  runtime::SpscRing<runtime::CommandResult> results(64);
  runtime::StopChannel stop_channel;
  std::atomic<std::uint64_t> client_activity{0};
  // ius-sim's clock, attached to only (never created: nothing is left behind if it never
  // comes), waiting with a timeout that a signal cuts short.
  std::unique_ptr<can::SharedClock> sim_clock, sim_done;
  if (!options.sim_clock.empty()) {
    std::fprintf(stderr, "ius-control: waiting for the simulator's clock '%s'\n",
                 options.sim_clock.c_str());
    const auto signalled = [] { return g_signal.load() != 0; };
    sim_clock = can::SharedClock::openWhenReady(options.sim_clock, 60.0, signalled);
    if (sim_clock) {
      sim_done = can::SharedClock::openWhenReady(options.sim_clock + "_done", 5.0, signalled);
    }
    if (!sim_clock || !sim_done) {
      std::fprintf(stderr,
                   "ius-control: stopped by a signal while waiting for the simulator's clock "
                   "'%s'\n",
                   options.sim_clock.c_str());
      return 1;
    }
  }
  auto stats = std::make_unique<runtime::CycleStatistics>(period_ns);
  runtime::RingLogger logger(1u << 14);
  runtime::LogFileOptions log_options;
  log_options.max_file_bytes = static_cast<std::uint64_t>(options.log_max_mb * 1024.0 * 1024.0);
  log_options.keep_files = options.log_keep;
  logger.start(options.log, log_options);  // appends: a restart keeps the crash evidence
  ipc::RobotStateWriter state_writer(state_shm);

  // The cycle source: ius-sim's shared clock in lockstep, else the wall clock.
  std::unique_ptr<runtime::CycleTrigger> trigger_owner;
  if (sim_clock) {
    trigger_owner = std::make_unique<SharedClockTrigger>(*sim_clock, *sim_done, period_ns,
                                                         options.sim_lost_after_s);
  } else {
    trigger_owner = std::make_unique<runtime::WallClockTrigger>(period_ns);
  }
  runtime::CycleTrigger& trigger = *trigger_owner;

  // The buses and drives: schedule check, masters, F/T, start-up to NMT operational.
  const bool use_can =
      options.io.empty() ? (!options.sim_clock.empty() || !board.simulated) : options.io == "can";
  if (!options.io.empty() && options.io != "can" && options.io != "none") {
    throw std::runtime_error("--io '" + options.io + "' is not can or none");
  }
  std::unique_ptr<CanRobotIo> can_io;
  if (use_can) {
    CanRobotIoOptions io_options;
    io_options.clock = sim_clock.get();
    io_options.bus_prefix = options.bus_prefix;
    io_options.candump_dir = options.candump_dir;
    can_io = std::make_unique<CanRobotIo>(board, io_options);
    for (const auto& bus : can_io->schedule().buses) {
      std::fprintf(stderr, "ius-control: %s\n", bus.describe().c_str());
    }
  }
  RobotIo* io = can_io.get();
  surface::SurfaceSlot surface_slot;
  ControlCore core(board, &surface_slot);
  if (can_io && board.ft) {
    std::string why;
    if (const auto stored = loadStoredTare(options.tare_file, options.tare_max_age_s, why)) {
      can_io->setFtTareOffset(stored->offset);
      core.useStoredTare();
      std::fprintf(stderr, "ius-control: F/T tare from '%s' (%.0f s old)\n",
                   options.tare_file.c_str(), stored->age_s);
    } else {
      std::fprintf(stderr, "ius-control: %s: the F/T is tared at reset, verified out of contact\n",
                   why.c_str());
    }
  }
  OperatorLinks links;
  links.commands = &commands;
  links.results = &results;
  links.stop = &stop_channel;
  links.client_activity = &client_activity;
  ControlLoop loop(board, trigger, links, *stats, logger, &state_writer, io, io ? &core : nullptr);
  std::unique_ptr<TelemetryWriter> telemetry;
  if (!options.telemetry_dir.empty()) {
    telemetry = std::make_unique<TelemetryWriter>(options.telemetry_dir);
    telemetry->start();
  }

  // `status` is the supervising client's heartbeat too (the command-age watch in surface mode).
  runtime::ServerOptions server_options;
  server_options.group = options.socket_group;
  // A reset answers when the drives report Operation Enabled (ControlCore::kResetTimeout of the
  // loop's clock, which may run slower than the wall clock in simulation).
  server_options.ack_timeout_s = options.ack_timeout_s;
  const runtime::CommandServer* status_server = nullptr;  // set right below, before start()
  std::atomic<const MeshIngest*> status_ingest{nullptr};  // set once the ingest exists
  runtime::CommandServer server(
      options.socket, runtime::commandLimitsFromBoard(board), commands, results, stop_channel,
      [&loop, &client_activity, &status_server, &stop_channel, &status_ingest] {
        client_activity.fetch_add(1, std::memory_order_relaxed);
        const MeshIngest* ingest = status_ingest.load();
        return describeStatus(loop.status(), status_server ? status_server->queued() : 0,
                              stop_channel.newestRequest(), ingest ? ingest->swapped() : 0);
      },
      server_options);
  status_server = &server;
  server.start();

  MeshIngestHooks hooks;
  hooks.in_contact = [&loop] { return loop.status().in_contact.load(); };
  // Where the probe is now: the RT loop's own robot-state channel.
  const ipc::RobotStateReader state_reader(state_shm);
  hooks.distance_to = [&state_reader](const geometry::TriangleMesh& mesh) -> std::optional<double> {
    const std::optional<ipc::RobotStateSample> state = state_reader.latest();
    if (!state) return std::nullopt;
    const Eigen::Vector3d tcp(state->tcp_position[0], state->tcp_position[1],
                              state->tcp_position[2]);
    return signedDistanceToMesh(mesh, tcp);
  };
  // Plausibility against the board, the surface build, then the slot (a refused mesh leaves the
  // previous surface in place).
  SurfaceSwap surface_swap(board, surface_slot);
  surface_swap.attachTo(hooks);
  MeshIngest ingest(mesh_shm, hooks, 0.001);
  status_ingest.store(&ingest);
  struct ForgetIngest {  // before the ingest goes, on every way out
    std::atomic<const MeshIngest*>& ingest;
    ~ForgetIngest() { ingest.store(nullptr); }
  } forget_ingest{status_ingest};
  ingest.start();

  // The buses' start-up runs in lockstep last, right before the RT loop takes the cycles over:
  // everything that takes time (the core, the socket, the mesh ingest) is ready by then, so
  // the cycles never pause between the two (ius-sim takes a long pause for a lost controller).
  std::int64_t first_cycle_ns = -1;  // telemetry's t = 0: this process's first cycle
  if (can_io) {
    runtime::CycleTick tick;
    canopen::StartupStatus status = canopen::StartupStatus::kInProgress;
    const std::int64_t limit_cycles = static_cast<std::int64_t>(5.0 * board.control.rate_hz);
    for (std::int64_t c = 0; c < limit_cycles && status == canopen::StartupStatus::kInProgress &&
                             g_signal.load() == 0 && trigger.waitForCycle(tick);
         ++c) {
      if (first_cycle_ns < 0) first_cycle_ns = tick.time_ns;
      status = can_io->startup();
      trigger.cycleDone(tick);
    }
    if (trigger.lost()) {
      throw std::runtime_error("the cycle trigger was lost during CAN start-up: " +
                               std::string(trigger.lostReason()));
    }
    if (g_signal.load() != 0) {
      std::fprintf(stderr,
                   "ius-control: signal %s during CAN start-up: the drives were never "
                   "enabled, exiting\n",
                   strsignal(g_signal.load()));
      return 0;
    }
    if (status != canopen::StartupStatus::kReady) {
      throw std::runtime_error("CAN start-up " +
                               std::string(status == canopen::StartupStatus::kFailed
                                               ? "failed: " + can_io->startupError()
                                               : "did not finish within 5 s"));
    }
    std::fprintf(stderr, "ius-control: CAN start-up done (%d masters)\n", can_io->masterCount());
  }

  if (telemetry) loop.attachTelemetry(telemetry.get(), options.telemetry_every, first_cycle_ns);
  runtime::RtThreadConfig rt_config;
  rt_config.name = "ius-control-rt";
  if (options.rt) {
    rt_config.cpu = board.control.rt_cpu;
    rt_config.priority = board.control.rt_priority;
  }
  std::fprintf(stderr, "ius-control: board %s, %.0f Hz, state '%s', mesh '%s', socket %s%s\n",
               board.name.c_str(), board.control.rate_hz, state_shm.c_str(), mesh_shm.c_str(),
               options.socket.c_str(), io ? "" : " (no robot I/O attached: runtime only)");
  {
    runtime::RtThread rt(rt_config, [&loop] { loop.run(); });
    runtime::printRtWarnings(rt.report());
    const std::int64_t start = runtime::monotonicNowNs();
    std::uint64_t tares_stored = 0;
    while (g_signal.load() == 0 && !loop.status().trigger_lost.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      // A verified tare (out of contact) is kept for the next start.
      const std::uint64_t tares = loop.status().tares.load(std::memory_order_acquire);
      if (can_io && can_io->ftDriver() && tares != tares_stored &&
          loop.status().tare.load() == static_cast<std::uint32_t>(core::TareState::kVerified)) {
        tares_stored = tares;
        const std::string error =
            saveStoredTare(options.tare_file, can_io->ftDriver()->tareOffset());
        if (!error.empty())
          std::fprintf(stderr, "warning: F/T tare not stored: %s\n", error.c_str());
      }
      if (options.duration_s > 0 &&
          static_cast<double>(runtime::monotonicNowNs() - start) * 1e-9 >= options.duration_s) {
        break;
      }
    }
    // Every way out (a signal, the end of --duration) runs the category-1 stop first: damped to
    // rest, then torque off with the brakes on, before the loop ends.
    if (!loop.status().trigger_lost.load()) {
      const ShutdownStop stop =
          runCategory1Stop(stop_channel, loop.status(), board.limits.stop1_duration_s);
      std::fprintf(stderr, "ius-control: %s%s: category-1 stop %s in %.3f s\n",
                   g_signal.load() ? "signal " : "end of run",
                   g_signal.load() ? strsignal(g_signal.load()) : "",
                   stop.torque_off ? "done, torque off" : "NOT confirmed", stop.wall_s);
    }
    trigger.requestStop();
  }
  // The RT loop has ended (an orchestrator holding the clock may let it run on now).
  std::fprintf(stderr, "ius-control: RT loop ended at cycle %llu\n",
               static_cast<unsigned long long>(loop.status().cycle.load()));
  // The loop has ended with torque off: the nodes go to NMT Pre-operational (CiA 301), on a
  // fresh trigger of the same clock (the simulator waits for these cycles as for the loop's).
  if (can_io && !loop.status().trigger_lost.load() && !loop.status().torque_on.load()) {
    std::unique_ptr<runtime::CycleTrigger> shutdown_trigger;
    if (sim_clock) {
      shutdown_trigger = std::make_unique<SharedClockTrigger>(*sim_clock, *sim_done, period_ns);
    } else {
      shutdown_trigger = std::make_unique<runtime::WallClockTrigger>(period_ns);
    }
    runtime::CycleTick tick;
    bool pre_operational = false;
    // Two heartbeat periods (10 ms) are enough; 100 cycles bound it.
    for (int c = 0; c < 100 && !pre_operational && shutdown_trigger->waitForCycle(tick); ++c) {
      pre_operational = can_io->shutdownCycle();
      shutdown_trigger->cycleDone(tick);
    }
    std::fprintf(stderr, "ius-control: NMT pre-operational %s\n",
                 pre_operational ? "reported by every node" : "NOT confirmed by every node");
  }
  if (loop.status().trigger_lost.load()) {
    std::fprintf(stderr, "ius-control: the cycle trigger was lost: %s\n", trigger.lostReason());
    exit_code = 1;
  }
  ingest.stop();
  server.stop();
  const runtime::LoggerTotals totals = logger.stop();
  if (telemetry) {
    const TelemetryTotals written = telemetry->stop();
    std::printf(
        "telemetry_rows_written %llu count\ntelemetry_rows_dropped %llu count\n"
        "telemetry_events_written %llu count\ntelemetry_events_dropped %llu count\n",
        static_cast<unsigned long long>(written.rows_written),
        static_cast<unsigned long long>(written.rows_dropped),
        static_cast<unsigned long long>(written.events_written),
        static_cast<unsigned long long>(written.events_dropped));
  }

  std::printf("%s", runtime::formatCycleSummary(stats->summary()).c_str());
  std::printf("log_records_written %llu count\nlog_records_dropped %llu count\n",
              static_cast<unsigned long long>(totals.written),
              static_cast<unsigned long long>(totals.dropped));
  const runtime::ServerCounters counters = server.counters();
  std::printf(
      "commands_accepted %llu count\ncommands_rejected %llu count\n"
      "commands_not_acknowledged %llu count\nclients_denied %llu count\n"
      "clients_dropped_slow %llu count\nclients_idle_closed %llu count\n",
      static_cast<unsigned long long>(counters.accepted),
      static_cast<unsigned long long>(counters.rejected),
      static_cast<unsigned long long>(counters.not_acknowledged),
      static_cast<unsigned long long>(counters.denied),
      static_cast<unsigned long long>(counters.dropped_slow_clients),
      static_cast<unsigned long long>(counters.idle_closed));
  const auto& safety_data = core.safetyData();
  std::printf("safety_events %zu count\nsafety_state %s\n", safety_data.log.size(),
              safety::toString(safety_data.state));
  for (std::size_t i = 0; i < safety_data.log.size(); ++i) {
    std::printf("safety_event %s value %g limit %g cycle %lld\n",
                safety::toString(safety_data.log[i].watch), safety_data.log[i].value,
                safety_data.log[i].limit, static_cast<long long>(safety_data.log[i].cycle));
  }
  std::printf("contact_force_n %.4f N\n", loop.status().normal_force_n.load());
  if (can_io) {
    std::printf("master_events %llu count\n",
                static_cast<unsigned long long>(can_io->masterEvents()));
    if (can_io->recorder()) {
      std::printf("candump_frames_dropped %llu count\n",
                  static_cast<unsigned long long>(can_io->recorder()->framesDropped()));
    }
  }
  std::printf(
      "meshes_swapped %llu count\nmeshes_rejected %llu count\n"
      "mesh_channel_reopened %llu count\n",
      static_cast<unsigned long long>(ingest.swapped()),
      static_cast<unsigned long long>(ingest.rejected()),
      static_cast<unsigned long long>(ingest.reopened()));
  if (!ingest.lastError().empty())
    std::printf("mesh_last_rejection %s\n", ingest.lastError().c_str());
  const std::string error = runtime::exportCycleStatistics(*stats, options.stats);
  if (!error.empty()) std::fprintf(stderr, "warning: %s\n", error.c_str());
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (const auto exit_code = parseOptions(argc, argv, options)) return *exit_code;
  try {
    using ius::apps::ProcessKind;
    const auto checks = ius::apps::runStartupChecks(options.board, ProcessKind::kControl);
    if (options.check) return ius::apps::printStartupChecks(checks, stdout);
    // The same checks gate every start: a board that fails one never drives the arm.
    if (!ius::apps::startupChecksPassed(checks)) {
      ius::apps::printStartupChecks(checks, stderr);
      std::fprintf(stderr, "ius-control: refusing to start: a start-up check failed\n");
      return 1;
    }
    const ius::board::Board board = ius::board::loadBoard(options.board);
    struct sigaction action {};
    action.sa_handler = onSignal;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return run(options, board);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ius-control: %s\n", error.what());
    return 1;
  }
}
