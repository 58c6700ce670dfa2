#pragma once
// Shared fixtures of the plant tests: the sim board and a well-conditioned configuration.
#include "board/board.hpp"

namespace ius::sim::testing {

inline board::Board simBoard() {
  return board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
}

// The Panda's home posture: probe pointing down, away from singularities and joint limits.
inline board::JointArray homePosture() {
  board::JointArray q;
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

}  // namespace ius::sim::testing
