#pragma once
// Triangle meshes as the project exchanges them (perception output, simulator ground truth,
// controller surface). Units are metres. Triangles are counter-clockwise seen from the outside,
// so (v1 - v0) x (v2 - v0) points out of the tissue. validateMesh() is the single gate every
// mesh passes before anything else uses it.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace ius::geometry {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, counter-clockwise from outside
};

struct MeshLimits {
  std::size_t max_vertices = 2'000'000;
  std::size_t max_triangles = 4'000'000;
  // A triangle whose area is below this (m^2) is degenerate: its normal is undefined.
  double min_triangle_area = 1e-14;
  // Vertices must satisfy |coordinate| <= this (m); catches unit mix-ups (mm given as m).
  double max_abs_coordinate = 100.0;
};

// Returns std::nullopt if the mesh is usable, otherwise a message naming the first bad field and
// its value, e.g. "vertices[12].y is nan" or "triangles[7][2] = 4100 is out of range [0, 4096)".
std::optional<std::string> validateMesh(const TriangleMesh& mesh, const MeshLimits& limits = {});

// Twice the signed-free area of triangle t (|(v1 - v0) x (v2 - v0)|).
double triangleDoubleArea(const TriangleMesh& mesh, int t);

// Sum of triangle areas (m^2).
double surfaceArea(const TriangleMesh& mesh);

}  // namespace ius::geometry
