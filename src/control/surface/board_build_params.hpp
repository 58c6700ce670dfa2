#pragma once
// The board's scan section as SurfaceBuildParams: every process that turns a mesh into the
// scanning surface (ius-control, ius-sim, the closed-loop rig) prepares it the same way.
#include <Eigen/Core>

#include "board/board.hpp"
#include "control/surface/surface_model.hpp"

namespace ius::surface {

// `origin`: where the procedure centres the chart (e.g. the localised plane centre).
SurfaceBuildParams buildParamsFromBoard(const board::Board& board, const Eigen::Vector3d& origin);

}  // namespace ius::surface
