#include "bench/peers/query_sets.hpp"

#include <algorithm>
#include <random>

namespace ius::bench::peers {
namespace {

struct SurfaceSampler {
  // A height field over the mesh's vertices: for (x, y), the highest vertex within a cell of
  // the grid, with its (area-weighted) normal. Coarse, but only the path's shape depends on it.
  explicit SurfaceSampler(const geometry::TriangleMesh& mesh) : mesh_(mesh) {
    normals_.assign(mesh.vertices.size(), Eigen::Vector3d::Zero());
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                    .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      for (int k = 0; k < 3; ++k) normals_[t[k]] += n;
    }
    for (auto& n : normals_) n.normalize();
  }
  // The upward-facing vertex nearest to (x, y) in the plane.
  int vertexBelow(double x, double y) const {
    int best = -1;
    double best_d2 = 1e300;
    for (std::size_t v = 0; v < mesh_.vertices.size(); ++v) {
      if (normals_[v].z() <= 0.2) continue;
      const double dx = mesh_.vertices[v].x() - x, dy = mesh_.vertices[v].y() - y;
      const double d2 = dx * dx + dy * dy;
      if (d2 < best_d2 ||
          (d2 < best_d2 + 1e-12 && mesh_.vertices[v].z() > mesh_.vertices[best].z())) {
        best_d2 = d2;
        best = static_cast<int>(v);
      }
    }
    return best;
  }
  const geometry::TriangleMesh& mesh_;
  std::vector<Eigen::Vector3d> normals_;
};

}  // namespace

std::vector<Eigen::Vector3d> rasterPath(const geometry::TriangleMesh& mesh, int samples_per_line) {
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi), half = 0.3 * (hi - lo);
  const SurfaceSampler sampler(mesh);
  const double heights[] = {0.02, 0.015, 0.01, 0.005, 0.0, -0.001, -0.002};
  // The path is the segment between surface anchors every `anchor_step` samples (brute force per
  // anchor is slow), offset along the interpolated normal.
  const int anchor_step = 50;
  std::vector<Eigen::Vector3d> path;
  path.reserve(static_cast<std::size_t>(7 * samples_per_line));
  for (int line = 0; line < 7; ++line) {
    const double y = centre.y() - half.y() + 2.0 * half.y() * line / 6.0;
    std::vector<Eigen::Vector3d> anchors;
    for (int i = 0; i <= samples_per_line; i += anchor_step) {
      const double x = centre.x() - half.x() + 2.0 * half.x() * i / samples_per_line;
      const int v = sampler.vertexBelow(x, y);
      const Eigen::Vector3d n = sampler.normals_[v];
      anchors.push_back(Eigen::Vector3d(x, y, mesh.vertices[v].z()) + heights[line] * n);
    }
    for (int i = 0; i < samples_per_line; ++i) {
      const int j = line % 2 ? samples_per_line - 1 - i : i;
      const int a = std::min(j / anchor_step, static_cast<int>(anchors.size()) - 2);
      const double w = static_cast<double>(j - a * anchor_step) / anchor_step;
      path.push_back((1.0 - w) * anchors[a] + w * anchors[a + 1]);
    }
  }
  return path;
}

std::vector<Eigen::Vector3d> randomPointsInGrownBox(const geometry::TriangleMesh& mesh, int count,
                                                    double margin_m, std::uint64_t seed) {
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  lo.array() -= margin_m;
  hi.array() += margin_m;
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    points.emplace_back(lo.x() + unit(random) * (hi.x() - lo.x()),
                        lo.y() + unit(random) * (hi.y() - lo.y()),
                        lo.z() + unit(random) * (hi.z() - lo.z()));
  }
  return points;
}

}  // namespace ius::bench::peers
