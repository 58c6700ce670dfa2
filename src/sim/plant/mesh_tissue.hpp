#pragma once
// The tissue surface as a triangle mesh (e.g. the brain dome), answered by the RT surface query
// (control/surface): signed distance from the angle-weighted pseudo-normal, the smooth
// interpolated normal for the force direction. Keeps its own query scratch, so it does not
// disturb the controller's warm start.
#include <memory>

#include "control/surface/closest_point.hpp"
#include "control/surface/surface_model.hpp"
#include "sim/plant/tissue_surface.hpp"

namespace ius::sim {

class MeshTissue final : public TissueSurface {
 public:
  explicit MeshTissue(std::shared_ptr<const surface::SurfaceModel> model);
  bool signedDistance(const Eigen::Vector3d& p, double& distance, Eigen::Vector3d& normal) override;
  const surface::SurfaceModel& model() const { return *model_; }

 private:
  std::shared_ptr<const surface::SurfaceModel> model_;
  surface::QueryScratch scratch_;
  surface::SurfacePoint point_;
};

}  // namespace ius::sim
