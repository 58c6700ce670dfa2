#include "geometry/triangle_mesh.hpp"

#include <cmath>
#include <sstream>

namespace ius::geometry {

namespace {
std::string formatDouble(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}
}  // namespace

std::optional<std::string> validateMesh(const TriangleMesh& mesh, const MeshLimits& limits) {
  if (mesh.vertices.empty()) return std::string("vertices is empty");
  if (mesh.triangles.empty()) return std::string("triangles is empty");
  if (mesh.vertices.size() > limits.max_vertices) {
    return "vertices has " + std::to_string(mesh.vertices.size()) + " entries, over capacity " +
           std::to_string(limits.max_vertices);
  }
  if (mesh.triangles.size() > limits.max_triangles) {
    return "triangles has " + std::to_string(mesh.triangles.size()) + " entries, over capacity " +
           std::to_string(limits.max_triangles);
  }
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double value = mesh.vertices[i][k];
      if (!std::isfinite(value)) {
        return "vertices[" + std::to_string(i) + "]." + kAxis[k] + " is " + formatDouble(value);
      }
      if (std::abs(value) > limits.max_abs_coordinate) {
        return "vertices[" + std::to_string(i) + "]." + kAxis[k] + " = " + formatDouble(value) +
               " exceeds max_abs_coordinate " + formatDouble(limits.max_abs_coordinate);
      }
    }
  }
  const auto vertex_count = static_cast<long long>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= vertex_count) {
        return "triangles[" + std::to_string(t) + "][" + std::to_string(k) +
               "] = " + std::to_string(tri[k]) + " is out of range [0, " +
               std::to_string(vertex_count) + ")";
      }
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      return "triangles[" + std::to_string(t) + "] = (" + std::to_string(tri[0]) + ", " +
             std::to_string(tri[1]) + ", " + std::to_string(tri[2]) +
             ") is degenerate: repeated vertex";
    }
    const double area = 0.5 * triangleDoubleArea(mesh, static_cast<int>(t));
    if (!(area >= limits.min_triangle_area)) {
      return "triangles[" + std::to_string(t) + "] is degenerate: area " + formatDouble(area) +
             " m^2 below min_triangle_area " + formatDouble(limits.min_triangle_area);
    }
  }
  return std::nullopt;
}

double triangleDoubleArea(const TriangleMesh& mesh, int t) {
  const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
  const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
  const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(tri[1])];
  const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(tri[2])];
  return (b - a).cross(c - a).norm();
}

double surfaceArea(const TriangleMesh& mesh) {
  double total = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    total += 0.5 * triangleDoubleArea(mesh, static_cast<int>(t));
  }
  return total;
}

}  // namespace ius::geometry
