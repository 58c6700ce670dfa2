#include "sim/plant/mesh_tissue.hpp"

#include <stdexcept>

namespace ius::sim {

MeshTissue::MeshTissue(std::shared_ptr<const surface::SurfaceModel> model)
    : model_(std::move(model)) {
  if (model_ == nullptr) throw std::invalid_argument("MeshTissue: no surface model");
}

bool MeshTissue::signedDistance(const Eigen::Vector3d& p, double& distance,
                                Eigen::Vector3d& normal) {
  if (!surface::closestPoint(*model_, scratch_, p, point_) || !point_.valid) return false;
  distance = point_.signed_distance;
  normal = point_.normal;
  return true;
}

}  // namespace ius::sim
