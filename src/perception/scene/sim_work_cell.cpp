#include "perception/scene/sim_work_cell.hpp"

#include <stdexcept>

namespace ius::perception {

SceneConfig simWorkCell(const board::Board& board, const WorkCellParams& params) {
  if (!board.markers) throw std::invalid_argument("board has no sensors.markers section");
  Mesh dome = geometry::makeBrainDome(params.dome);
  for (auto& v : dome.vertices) v = params.base_T_phantom * v;
  const Eigen::Vector3d centre = params.base_T_phantom.translation();
  SceneConfig config = defaultSceneConfig(*board.markers, dome, centre, params.marker_half_side_m);
  config.table_point = board.limits.keep_out.point;
  config.table_normal = board.limits.keep_out.normal;
  return config;
}

}  // namespace ius::perception
