// Fuzz target: URDF model building (control/model/model_builder.hpp buildModel) on arbitrary URDF
// text, for the sim board's chain panda_link0 -> panda_link8 with its tool frames and payloads.
// Oracle: a Model or a ModelError naming the reason; anything else is a finding.
#include <cstdlib>
#include <string_view>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"
#include "fuzz_support.hpp"

using namespace ius;

namespace {

const model::ChainSpec& simSpec() {
  static const model::ChainSpec spec = [] {
    model::ChainSpec made = model::chainSpecFromBoard(board::loadBoard(IUS_BOARDS_DIR "/sim"));
    made.urdf_path = (fuzz::scratchDir() / "model.urdf").string();
    return made;
  }();
  return spec;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const model::ChainSpec& spec = simSpec();
  fuzz::writeFile(spec.urdf_path, data, size);
  try {
    const model::Model built = model::buildModel(spec);
    (void)built;
  } catch (const model::ModelError& error) {
    if (std::string_view(error.what()).empty()) std::abort();
  }
  return 0;
}
