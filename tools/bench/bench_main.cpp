// ius-bench: runs every registered benchmark against one board and prints `name value unit`.
//   ius-bench [--board DIR] [--only SUBSTRING]
// --board defaults to $IUS_BOARD, else the build tree's boards/sim or, installed,
// /etc/ius/boards/sim (common/board_path.hpp). --help exits 0, a bad argument 2.
#include <cstdio>
#include <exception>
#include <string>

#include "bench/bench_list.hpp"
#include "board/board.hpp"
#include "common/board_path.hpp"
#include "common/command_line.hpp"

int main(int argc, char** argv) {
  std::string board_dir = ius::paths::defaultBoardDir().string();
  std::string only;
  CLI::App app{"ius-bench: runs the benchmarks against one board, printing `name value unit`"};
  app.add_option("--board", board_dir, "board directory ($IUS_BOARD overrides the default)")
      ->capture_default_str();
  app.add_option("--only", only, "run only the benchmarks whose name contains this");
  if (const auto exit = ius::cli::parse(app, argc, argv)) return *exit;
  try {
    const ius::board::Board board = ius::board::loadBoard(board_dir);
    const ius::bench::Context context{board};
    for (const auto& entry : ius::bench::registry()) {
      if (!only.empty() && std::string(entry.name).find(only) == std::string::npos) continue;
      std::fprintf(stderr, "# %s\n", entry.name);
      entry.function(context);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ius-bench: %s\n", error.what());
    return 1;
  }
  return 0;
}
