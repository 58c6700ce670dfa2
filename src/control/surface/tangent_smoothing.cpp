#include "control/surface/tangent_smoothing.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace ius::surface {

namespace {

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};

struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
  }
};

}  // namespace

void smoothTangentField(const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<Eigen::Vector3d>& normals, double sigma_m,
                        std::vector<Eigen::Vector3d>& values) {
  if (!(sigma_m > 0.0) || vertices.empty()) return;
  const double radius = 3.0 * sigma_m;
  const double cell = radius;
  auto keyOf = [&](const Eigen::Vector3d& p) {
    return CellKey{static_cast<std::int64_t>(std::floor(p.x() / cell)),
                   static_cast<std::int64_t>(std::floor(p.y() / cell)),
                   static_cast<std::int64_t>(std::floor(p.z() / cell))};
  };
  std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
  for (std::size_t i = 0; i < vertices.size(); ++i)
    grid[keyOf(vertices[i])].push_back(static_cast<int>(i));
  const double inv_two_sigma_sq = 1.0 / (2.0 * sigma_m * sigma_m);
  std::vector<Eigen::Vector3d> smoothed(values.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3d& p = vertices[i];
    const CellKey k = keyOf(p);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(CellKey{k.x + dx, k.y + dy, k.z + dz});
          if (it == grid.end()) continue;
          for (const int j : it->second) {
            const double r2 = (vertices[static_cast<std::size_t>(j)] - p).squaredNorm();
            if (r2 > radius * radius) continue;
            sum += std::exp(-r2 * inv_two_sigma_sq) * values[static_cast<std::size_t>(j)];
          }
        }
      }
    }
    const Eigen::Vector3d& n = normals[i];
    const Eigen::Vector3d tangent = sum - n * n.dot(sum);
    smoothed[i] = tangent.norm() > 1e-12 ? tangent.normalized() : values[i];
  }
  values.swap(smoothed);
}

}  // namespace ius::surface
