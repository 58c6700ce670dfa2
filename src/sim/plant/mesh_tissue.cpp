#include "sim/plant/mesh_tissue.hpp"

#include <algorithm>
#include <stdexcept>

namespace ius::sim {

MeshTissue::MeshTissue(std::shared_ptr<const surface::SurfaceModel> model)
    : model_(std::move(model)) {
  if (model_ == nullptr) throw std::invalid_argument("MeshTissue: no surface model");
}

bool MeshTissue::signedDistance(const Eigen::Vector3d& p, double& distance,
                                Eigen::Vector3d& normal) {
  return query(scratch_, p, distance, normal);
}

bool MeshTissue::sampleSignedDistance(int sample, const Eigen::Vector3d& p, double& distance,
                                      Eigen::Vector3d& normal) {
  if (sample < 0) return query(scratch_, p, distance, normal);
  const auto index = static_cast<std::size_t>(sample);
  while (sample_scratch_.size() <= index) {
    sample_scratch_.push_back(std::make_unique<surface::QueryScratch>());
  }
  return query(*sample_scratch_[index], p, distance, normal);
}

bool MeshTissue::query(surface::QueryScratch& scratch, const Eigen::Vector3d& p, double& distance,
                       Eigen::Vector3d& normal) {
  if (!surface::closestPoint(*model_, scratch, p, point_) || !point_.valid) return false;
  if (point_.feature == surface::SurfaceFeature::kEdge) return answerOnEdge(p, distance, normal);
  distance = point_.signed_distance;
  normal = point_.normal;
  return true;
}

// A closest point on an edge is on both of its triangles; which one the search reports depends
// on its history (warm start, the order of earlier queries), and the interpolated normal's last
// bits on which. The answer is made a function of p alone: always from the edge's first
// triangle (the lower index), with the formulas of surface::closestPoint, when that triangle
// puts p's closest point on the same edge (it may not by rounding: then the search's answer).
bool MeshTissue::answerOnEdge(const Eigen::Vector3d& p, double& distance,
                              Eigen::Vector3d& normal) const {
  const surface::SurfaceModel& m = *model_;
  const auto edge = static_cast<std::size_t>(
      m.triangle_edges[static_cast<std::size_t>(point_.triangle)][point_.feature_index]);
  const Eigen::Vector2i& sides = m.edge_triangles[edge];
  const int first = sides[1] < 0 ? sides[0] : std::min(sides[0], sides[1]);
  const Eigen::Vector3i& tri = m.mesh.triangles[static_cast<std::size_t>(first)];
  const auto vertex = [&](int k) -> const Eigen::Vector3d& {
    return m.mesh.vertices[static_cast<std::size_t>(tri[k])];
  };
  const surface::TriangleClosestPoint hit =
      surface::closestPointOnTriangle(p, vertex(0), vertex(1), vertex(2));
  if (hit.feature != surface::SurfaceFeature::kEdge ||
      static_cast<std::size_t>(
          m.triangle_edges[static_cast<std::size_t>(first)][hit.feature_index]) != edge) {
    // Rounding put p just off that edge on the first triangle: keep the search's answer.
    distance = point_.signed_distance;
    normal = point_.normal;
    return true;
  }
  const Eigen::Vector3d diff = p - hit.point;
  const Eigen::Vector3d& pseudo = m.edge_normals[edge];
  distance = (pseudo.dot(diff) >= 0.0 ? 1.0 : -1.0) * diff.norm();
  Eigen::Vector3d interpolated = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    interpolated += hit.barycentric[k] * m.orientation_normals[static_cast<std::size_t>(tri[k])];
  }
  normal = interpolated / interpolated.norm();
  return true;
}

}  // namespace ius::sim
