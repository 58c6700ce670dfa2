#include "control/surface/board_build_params.hpp"

namespace ius::surface {

SurfaceBuildParams buildParamsFromBoard(const board::Board& board, const Eigen::Vector3d& origin) {
  SurfaceBuildParams params;
  params.chart.origin = origin;
  params.chart.s1_direction = board.scan.chart_s1_direction;
  params.chart.focus_radius = board.scan.chart_focus_radius_m;
  params.orientation_smoothing_m = board.scan.orientation_smoothing_m;
  return params;
}

}  // namespace ius::surface
