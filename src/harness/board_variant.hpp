#pragma once
// A scenario's board: the source board folder as is, or a copy in a scratch folder with the
// scenario's edits applied to its board.yaml (fields set or removed, raw text replaced), so a
// scenario can tighten a limit or plant exactly the fault the loader must refuse. Not RT.
#include <filesystem>
#include <vector>

#include "harness/scenario.hpp"

namespace ius::harness {

// Copies every file of `board_dir` into `out_dir` and applies `edits` to board.yaml there.
// Throws std::runtime_error naming an edit whose path does not exist (a scenario typo) or a
// text replacement whose text does not occur.
void writeBoardVariant(const std::filesystem::path& board_dir, const std::vector<BoardEdit>& edits,
                       const std::filesystem::path& out_dir);

}  // namespace ius::harness
