#pragma once
#include <stdexcept>

namespace ius::board {

// A board that cannot be used. The message names the file, the field path, the value found and
// what was expected, e.g.
//   boards/sim/board.yaml: limits.force.contact_limit_n = -3: expected a number > 0
struct BoardError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ius::board
