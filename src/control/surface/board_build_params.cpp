#include "control/surface/board_build_params.hpp"

namespace ius::surface {

SurfaceBuildParams buildParamsFromBoard(const board::Board& board, const Eigen::Vector3d& origin) {
  SurfaceBuildParams params;
  params.chart.origin = origin;
  params.chart.s1_direction = board.scan.chart_s1_direction;
  params.chart.focus_radius = board.scan.chart_focus_radius_m;
  // The yaw frame's chart directions are smoothed over the same scale as the normals.
  params.chart.direction_smoothing_m = board.scan.orientation_smoothing_m;
  params.orientation_smoothing_m = board.scan.orientation_smoothing_m;
  params.weld_tolerance_m = board.scan.weld_tolerance_m;
  params.region_radius_m = board.scan.region_radius_m;
  params.region_max_angle_deg = board.scan.region_max_angle_deg;
  params.smooth_max_edge_m = board.scan.smooth_max_edge_m;
  params.orientation_face = FaceFootprint{
      board.scan.orientation_face_resting ? FaceFootprint::Model::kResting
                                          : FaceFootprint::Model::kArea,
      board.scan.orientation_face_length_m, board.scan.orientation_face_width_m,
      board.scan.orientation_face_length_direction, board.scan.orientation_face_depth_m};
  if (board.scan.envelope_bridge_radius_m > 0.0) {
    params.envelope =
        EnvelopeParams{board.scan.envelope_spacing_m, board.scan.envelope_bridge_radius_m,
                       board.scan.envelope_smoothing_m};
  }
  return params;
}

}  // namespace ius::surface
