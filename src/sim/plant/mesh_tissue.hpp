#pragma once
// The tissue surface as a triangle mesh (e.g. the brain dome), answered by the RT surface query
// (control/surface): signed distance from the angle-weighted pseudo-normal, the smooth
// interpolated normal for the force direction. Keeps its own query scratch, so it does not
// disturb the controller's warm start, and one per contact sample (sampleSignedDistance): the
// query's warm start (control/surface/closest_point.hpp) pays off for a point that moves by
// micrometres between calls, as each sample does from one plant step to the next, but not for
// one scratch shared by samples millimetres apart (each call would be a fresh search). The
// warm start changes no answer, only how fast it comes: a closest point on an edge (on both of
// its triangles) is answered from the edge's lower-index triangle, whichever one the search
// found (its interpolated normal differed in the last bits between the two), so the answer is
// a function of p alone, bit for bit. The per-sample scratch grows on
// a sample's first call (about 10 kB each).
#include <memory>
#include <vector>

#include "control/surface/closest_point.hpp"
#include "control/surface/surface_model.hpp"
#include "sim/plant/tissue_surface.hpp"

namespace ius::sim {

class MeshTissue final : public TissueSurface {
 public:
  explicit MeshTissue(std::shared_ptr<const surface::SurfaceModel> model);
  bool signedDistance(const Eigen::Vector3d& p, double& distance, Eigen::Vector3d& normal) override;
  bool sampleSignedDistance(int sample, const Eigen::Vector3d& p, double& distance,
                            Eigen::Vector3d& normal) override;
  const surface::SurfaceModel& model() const { return *model_; }

 private:
  bool query(surface::QueryScratch& scratch, const Eigen::Vector3d& p, double& distance,
             Eigen::Vector3d& normal);
  bool answerOnEdge(const Eigen::Vector3d& p, double& distance, Eigen::Vector3d& normal) const;

  std::shared_ptr<const surface::SurfaceModel> model_;
  surface::QueryScratch scratch_;
  std::vector<std::unique_ptr<surface::QueryScratch>> sample_scratch_;
  surface::SurfacePoint point_;
};

}  // namespace ius::sim
