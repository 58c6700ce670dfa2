#pragma once
// Start-up only: reads the URDF (urdfdom) into the fixed-size Model. May allocate and throw.
#include <stdexcept>
#include <string>
#include <vector>

#include "board/board.hpp"
#include "control/model/model.hpp"

namespace ius::model {

struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ChainSpec {
  std::string urdf_path;
  std::string base_link;
  std::string tip_link;  // the flange; tool frames and payloads attach to it
  Vector3 gravity = Vector3(0.0, 0.0, -9.81);
  std::vector<board::ToolFrame> tool_frames;
  std::vector<board::Payload> payloads;
};

// Builds the model of the chain base_link -> tip_link. It must hold exactly kDof revolute or
// continuous joints; fixed joints are folded into the bodies. Throws ModelError with the reason.
// A malformed URDF (a cycle, a link with two parent joints, a missing link, a tip not below the
// base) is an error naming the joint or link; the walk visits each link once, so it cannot loop.
Model buildModel(const ChainSpec& spec);

// The chain the board describes: its URDF, flange, tool frames and payloads.
ChainSpec chainSpecFromBoard(const board::Board& board);
Model buildModel(const board::Board& board);

// Rotation from URDF roll-pitch-yaw (fixed axes X, then Y, then Z): the board's.
using board::rotationFromRpy;

}  // namespace ius::model
