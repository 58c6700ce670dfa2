#pragma once
// A bounding-volume hierarchy over a triangle mesh for ray casting (the renderer) and closest-point
// queries (ground-truth error). Built once; queries are const and thread-safe.
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "perception/core/mesh.hpp"

namespace ius::perception {

struct RayHit {
  double t = std::numeric_limits<double>::infinity();  // along the (unnormalised) direction
  int triangle = -1;
  bool hit() const { return triangle >= 0; }
};

struct ClosestPoint {
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int triangle = -1;
};

class TriangleBvh {
 public:
  // Throws std::invalid_argument for an empty mesh or a triangle index out of range.
  explicit TriangleBvh(const Mesh& mesh);

  // Nearest hit with t in (t_min, t_max).
  RayHit intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                   double t_min = 1e-9,
                   double t_max = std::numeric_limits<double>::infinity()) const;

  ClosestPoint closest(const Eigen::Vector3d& query) const;

  const Eigen::Vector3d& normal(int triangle) const { return normals_[triangle]; }
  const Mesh& mesh() const { return mesh_; }

 private:
  struct Node {
    Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
    std::int32_t first = 0;  // leaf: first triangle in order_; inner: right child (left = this + 1)
    std::int32_t count = 0;  // leaf: triangle count; inner: 0
  };
  int build(int begin, int end, std::vector<Eigen::Vector3f>& centroids);

  Mesh mesh_;
  std::vector<Eigen::Vector3d> normals_;
  std::vector<std::int32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace ius::perception
