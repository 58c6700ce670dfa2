// ius-bench: runs every registered benchmark against one board and prints `name value unit`.
//   ius-bench [--board DIR] [--only SUBSTRING]
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "bench/bench_list.hpp"
#include "board/board.hpp"

int main(int argc, char** argv) {
  std::string board_dir = "boards/sim";
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--board") == 0 && i + 1 < argc) {
      board_dir = argv[++i];
    } else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc) {
      only = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--board DIR] [--only SUBSTRING]\n", argv[0]);
      return 2;
    }
  }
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
