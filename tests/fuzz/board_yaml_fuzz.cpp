// Fuzz target: the board loader (board/board.hpp loadBoard) on arbitrary board.yaml text, in a
// scratch folder beside a copy of the sim board's URDF. Oracle: the load succeeds or throws
// BoardError (a message naming the file); any other exception or a crash is a finding.
#include <cstdlib>
#include <filesystem>

#include "board/board.hpp"
#include "board/board_error.hpp"
#include "fuzz_support.hpp"

using namespace ius;

namespace {

const std::filesystem::path& boardDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path made = fuzz::scratchDir() / "board";
    std::filesystem::create_directories(made);
    std::filesystem::copy_file(IUS_BOARDS_DIR "/sim/panda.urdf", made / "panda.urdf",
                               std::filesystem::copy_options::overwrite_existing);
    return made;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& dir = boardDir();
  fuzz::writeFile(dir / "board.yaml", data, size);
  try {
    const board::Board loaded = board::loadBoard(dir);
    (void)loaded;
  } catch (const board::BoardError& error) {
    if (std::string_view(error.what()).empty()) std::abort();
  }
  return 0;
}
