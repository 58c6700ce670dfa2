#pragma once
// The sim board and its robot model, loaded once per test binary.
#include <string>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"

namespace ius::testing {

inline const board::Board& simBoard() {
  static const board::Board board = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  return board;
}

inline const model::Model& simModel() {
  static const model::Model robot = model::buildModel(simBoard());
  return robot;
}

// The board's posture: the probe points straight down.
inline model::JointVector homePosture() {
  return simBoard().gains.nullspace.posture;
}

}  // namespace ius::testing
