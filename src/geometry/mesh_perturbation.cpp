#include "geometry/mesh_perturbation.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace ius::geometry {

namespace {
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Box-Muller on the standard-fixed engine, so noise is identical across platforms.
double standardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}
}  // namespace

TriangleMesh addNoise(const TriangleMesh& mesh, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  TriangleMesh noisy = mesh;
  for (auto& v : noisy.vertices) {
    for (int k = 0; k < 3; ++k) v[k] += sigma * standardNormal(rng);
  }
  return noisy;
}

TriangleMesh punchHoles(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& centres,
                        double radius) {
  TriangleMesh result;
  std::vector<int> new_index(mesh.vertices.size(), -1);
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d centroid = (mesh.vertices[static_cast<std::size_t>(tri[0])] +
                                      mesh.vertices[static_cast<std::size_t>(tri[1])] +
                                      mesh.vertices[static_cast<std::size_t>(tri[2])]) /
                                     3.0;
    bool removed = false;
    for (const auto& centre : centres) {
      if ((centroid - centre).norm() < radius) {
        removed = true;
        break;
      }
    }
    if (removed) continue;
    Eigen::Vector3i kept;
    for (int k = 0; k < 3; ++k) {
      int& index = new_index[static_cast<std::size_t>(tri[k])];
      if (index < 0) {
        index = static_cast<int>(result.vertices.size());
        result.vertices.push_back(mesh.vertices[static_cast<std::size_t>(tri[k])]);
      }
      kept[k] = index;
    }
    result.triangles.push_back(kept);
  }
  return result;
}

TriangleMesh punchHoles(const TriangleMesh& mesh, const HoleParams& params) {
  if (mesh.vertices.empty()) return mesh;
  Eigen::Vector3d lo = mesh.vertices[0];
  Eigen::Vector3d hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d middle = 0.5 * (lo + hi);
  const Eigen::Vector3d half = 0.5 * (hi - lo) * params.interior_fraction;
  std::mt19937_64 rng(params.seed);
  std::vector<Eigen::Vector3d> centres;
  // Bounded rejection sampling; a degenerate request yields fewer holes rather than a hang.
  for (int attempt = 0; attempt < 1000 && static_cast<int>(centres.size()) < params.count;
       ++attempt) {
    const auto& v = mesh.vertices[static_cast<std::size_t>(rng() % mesh.vertices.size())];
    if (((v - middle).head<2>().cwiseAbs() - half.head<2>()).maxCoeff() <= 0.0) {
      centres.push_back(v);
    }
  }
  return punchHoles(mesh, centres, params.radius);
}

}  // namespace ius::geometry
