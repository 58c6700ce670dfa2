#pragma once
// The triangle mesh perception produces and consumes (vertices in metres, counter-clockwise
// triangles seen from outside).
#include <vector>

#include <Eigen/Geometry>

namespace ius::perception {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

}  // namespace ius::perception
