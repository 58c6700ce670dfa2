// ius-bench: runs every registered benchmark against one board and prints `name value unit`.
//   ius-bench [--board DIR] [--only NAME[,NAME...]] [--list]
// --board defaults to $IUS_BOARD, else the build tree's boards/sim or, installed,
// /etc/ius/boards/sim (common/board_path.hpp). --only takes exact benchmark names (those --list
// prints); an unknown name is an error that lists the known ones. The run starts and ends with
// the 1-minute load average (bench_loadavg_start, bench_loadavg_end), so a reader can discard a
// run taken on a loaded machine. --help exits 0, a bad argument 2.
// The peers' OpenMP runtime reads OMP_WAIT_POLICY when it loads, before main: without it set,
// ius-bench sets it to passive and re-executes itself, so idle OpenMP workers sleep instead of
// spinning against the benchmark on a 2-core machine.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench/bench_list.hpp"
#include "bench/bench_selection.hpp"
#include "board/board.hpp"
#include "common/board_path.hpp"
#include "common/command_line.hpp"

namespace {

double oneMinuteLoadAverage() {
  double load[1] = {0.0};
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") == nullptr) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: then run as we are
  }
  std::string board_dir = ius::paths::defaultBoardDir().string();
  std::string only;
  bool list = false;
  CLI::App app{"ius-bench: runs the benchmarks against one board, printing `name value unit`"};
  app.add_option("--board", board_dir, "board directory ($IUS_BOARD overrides the default)")
      ->capture_default_str();
  app.add_option("--only", only, "run only these benchmarks (exact names, comma-separated)");
  app.add_flag("--list", list, "list the benchmark names and exit");
  if (const auto exit = ius::cli::parse(app, argc, argv)) return *exit;

  std::vector<std::string> known;
  for (const auto& entry : ius::bench::registry()) known.emplace_back(entry.name);
  if (list) {
    for (const auto& name : known) std::printf("%s\n", name.c_str());
    return 0;
  }
  const auto selection = ius::bench::selectBenchmarks(only, known);
  if (!selection.error.empty()) {
    std::fprintf(stderr, "ius-bench: %s\n", selection.error.c_str());
    return 2;
  }
  try {
    const ius::board::Board board = ius::board::loadBoard(board_dir);
    const ius::bench::Context context{board};
    ius::bench::report("bench_loadavg_start", oneMinuteLoadAverage(), "load");
    for (const auto& entry : ius::bench::registry()) {
      if (!selection.selected.contains(entry.name)) continue;
      std::fprintf(stderr, "# %s (load %.2f)\n", entry.name, oneMinuteLoadAverage());
      entry.function(context);
    }
    ius::bench::report("bench_loadavg_end", oneMinuteLoadAverage(), "load");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ius-bench: %s\n", error.what());
    return 1;
  }
  return 0;
}
