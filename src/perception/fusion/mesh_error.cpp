#include "perception/fusion/mesh_error.hpp"

#include <algorithm>
#include <cmath>

#include "perception/scene/triangle_bvh.hpp"

namespace ius::perception {

MeshErrorReport meshError(const Mesh& reconstructed, const Mesh& ground_truth,
                          const std::function<bool(const Eigen::Vector3d&)>& gt_region,
                          double coverage_distance_m) {
  MeshErrorReport r;
  if (reconstructed.triangles.empty()) return r;
  const TriangleBvh gt(ground_truth);
  std::vector<double> d;
  d.reserve(reconstructed.vertices.size());
  double sum2 = 0.0;
  for (const auto& v : reconstructed.vertices) {
    const double e = gt.closest(v).distance;
    d.push_back(e);
    sum2 += e * e;
  }
  r.samples = static_cast<int>(d.size());
  r.rms_m = std::sqrt(sum2 / double(d.size()));
  std::sort(d.begin(), d.end());
  r.p95_m = d[std::min(d.size() - 1, static_cast<size_t>(0.95 * double(d.size())))];
  r.max_m = d.back();
  const TriangleBvh rec(reconstructed);
  int covered = 0;
  for (const auto& v : ground_truth.vertices) {
    if (!gt_region(v)) continue;
    ++r.gt_samples;
    covered += rec.closest(v).distance <= coverage_distance_m;
  }
  r.coverage = r.gt_samples ? double(covered) / r.gt_samples : 0.0;
  return r;
}

}  // namespace ius::perception
