// ius-control: the RT control process.
//   ius-control [--board DIR] [--duration S] [--socket PATH] [--log PATH] [--stats PATH]
//               [--state-shm NAME] [--mesh-shm NAME] [--no-rt]
//   ius-control --check-rt [--board DIR]
// Loads the board, locks memory, starts the non-RT threads (command socket, mesh ingest,
// logger drain) and the RT thread on the board's CPU and priority, runs until SIGINT/SIGTERM or
// --duration, then prints and exports the latency statistics.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "apps/control/control_loop.hpp"
#include "apps/control/mesh_ingest.hpp"
#include "board/board.hpp"
#include "control/runtime/command_parser.hpp"
#include "control/runtime/command_server.hpp"
#include "control/runtime/rt_check.hpp"
#include "control/runtime/rt_thread.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) {
  g_stop.store(true);
}

struct Options {
  std::string board = "boards/sim";
  bool check_rt = false;
  bool rt = true;
  double duration_s = 0.0;  // 0: until a signal
  std::string socket = "/tmp/ius-control.sock";
  std::string log = "ius-control-rt.log";
  std::string stats = "ius-control-stats.txt";
  std::string state_shm;  // default "/ius-<board>-state"
  std::string mesh_shm;   // default "/ius-<board>-mesh"
};

[[noreturn]] void usage(const char* program) {
  std::fprintf(stderr,
               "usage: %s [--board DIR] [--duration S] [--socket PATH] [--log PATH] "
               "[--stats PATH] [--state-shm NAME] [--mesh-shm NAME] [--no-rt] | --check-rt\n",
               program);
  std::exit(2);
}

Options parseOptions(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(argv[0]);
      return argv[++i];
    };
    if (arg == "--board")
      options.board = value();
    else if (arg == "--check-rt")
      options.check_rt = true;
    else if (arg == "--no-rt")
      options.rt = false;
    else if (arg == "--duration")
      options.duration_s = std::atof(value().c_str());
    else if (arg == "--socket")
      options.socket = value();
    else if (arg == "--log")
      options.log = value();
    else if (arg == "--stats")
      options.stats = value();
    else if (arg == "--state-shm")
      options.state_shm = value();
    else if (arg == "--mesh-shm")
      options.mesh_shm = value();
    else
      usage(argv[0]);
  }
  return options;
}

int checkRt(const ius::board::Board& board) {
  const auto inputs =
      ius::runtime::readRtCheckInputs(board.control.rt_cpu, board.control.rt_priority);
  std::fputs(ius::runtime::formatRtCheck(ius::runtime::evaluateRtCheck(inputs)).c_str(), stdout);
  return 0;  // a report, not a gate: development machines are not RT
}

int run(const Options& options, const ius::board::Board& board) {
  using namespace ius;
  using namespace ius::apps;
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
  auto stats = std::make_unique<runtime::CycleStatistics>(period_ns);
  runtime::RingLogger logger(1u << 14);
  logger.start(options.log);
  ipc::RobotStateWriter state_writer(state_shm);

  // WIRING: bring up the buses and drives here (CAN engineer's master: NMT, SDO PDO mapping,
  // CiA 402 to Operation Enabled, bus load check) and pass the RobotIo to the loop; with
  // --clock sim use runtime::ExternalClockTrigger driven by ius-sim's clock.
  RobotIo* io = nullptr;
  runtime::WallClockTrigger trigger(period_ns);
  ControlLoop loop(board, trigger, commands, *stats, logger, &state_writer, io);

  runtime::CommandServer server(
      options.socket, runtime::commandLimitsFromBoard(board), commands, [&loop] {
        const auto& s = loop.status();
        return std::string("mode=") +
               runtime::toString(static_cast<runtime::CommandType>(s.mode.load())) +
               " cycle=" + std::to_string(s.cycle.load()) +
               " last_command=" + std::to_string(s.last_command.load()) +
               " io=" + (s.io_attached.load() ? "attached" : "none");
      });
  server.start();

  MeshIngestHooks hooks;
  hooks.in_contact = [&loop] { return loop.status().in_contact.load(); };
  // WIRING: hooks.distance_to and hooks.swap_in from the surface library (SurfaceSlot).
  MeshIngest ingest(mesh_shm, hooks, 0.001);
  ingest.start();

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
    while (!g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (options.duration_s > 0 &&
          static_cast<double>(runtime::monotonicNowNs() - start) * 1e-9 >= options.duration_s) {
        break;
      }
    }
    // WIRING: a category-1 stop runs here before the trigger stops.
    trigger.requestStop();
  }
  ingest.stop();
  server.stop();
  const runtime::LoggerTotals totals = logger.stop();

  std::printf("%s", runtime::formatCycleSummary(stats->summary()).c_str());
  std::printf("log_records_written %llu count\nlog_records_dropped %llu count\n",
              static_cast<unsigned long long>(totals.written),
              static_cast<unsigned long long>(totals.dropped));
  std::printf("commands_accepted %llu count\ncommands_rejected %llu count\n",
              static_cast<unsigned long long>(server.accepted()),
              static_cast<unsigned long long>(server.rejected()));
  std::printf("meshes_swapped %llu count\nmeshes_rejected %llu count\n",
              static_cast<unsigned long long>(ingest.swapped()),
              static_cast<unsigned long long>(ingest.rejected()));
  const std::string error = runtime::exportCycleStatistics(*stats, options.stats);
  if (!error.empty()) std::fprintf(stderr, "warning: %s\n", error.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parseOptions(argc, argv);
  try {
    const ius::board::Board board = ius::board::loadBoard(options.board);
    if (options.check_rt) return checkRt(board);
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
