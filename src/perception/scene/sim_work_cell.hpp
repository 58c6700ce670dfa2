#pragma once
// The sim board's work cell: the brain dome (the plant's ground-truth phantom) on the table, with
// the board's four markers at the corners of a square around it.
#include <Eigen/Geometry>

#include "board/board.hpp"
#include "geometry/brain_dome.hpp"
#include "perception/scene/sim_scene.hpp"

namespace ius::perception {

struct WorkCellParams {
  // Where the dome's own frame (z up, standing on z = 0) sits in the robot base frame.
  // TODO(lead): take this from the board's plant section once the plant places the phantom.
  Eigen::Isometry3d base_T_phantom = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, 0.0));
  geometry::BrainDomeParams dome;
  double marker_half_side_m = 0.115;  // marker centres at (+-h, +-h) around the dome
};

// Throws std::invalid_argument if the board has no markers section.
SceneConfig simWorkCell(const board::Board& board, const WorkCellParams& params = {});

}  // namespace ius::perception
