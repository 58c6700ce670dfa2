#pragma once
// Analytic meshes for the perception tests (independent of the geometry module).
#include <cmath>

#include "perception/core/mesh.hpp"

namespace ius::perception::testing {

// A spherical cap of radius r whose rim (at height rim_z) sits on the plane z = base_z, centred at
// (cx, cy): the cap's sphere centre lies below the plane. Outward-facing, open at the rim.
inline Mesh sphericalCap(const Eigen::Vector3d& base_centre, double radius, double height,
                         int rings = 60, int segments = 120) {
  Mesh mesh;
  const double centre_offset = radius - height;  // sphere centre below the base plane
  const double theta_max = std::acos(centre_offset / radius);
  const Eigen::Vector3d sphere_centre = base_centre - Eigen::Vector3d(0, 0, centre_offset);
  mesh.vertices.push_back(sphere_centre + Eigen::Vector3d(0, 0, radius));
  for (int r = 1; r <= rings; ++r) {
    const double theta = theta_max * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      mesh.vertices.push_back(sphere_centre +
                              radius * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                       std::sin(theta) * std::sin(phi),
                                                       std::cos(theta)));
    }
  }
  auto index = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) mesh.triangles.emplace_back(0, index(1, s), index(1, s + 1));
  for (int r = 1; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      mesh.triangles.emplace_back(index(r, s), index(r + 1, s), index(r + 1, s + 1));
      mesh.triangles.emplace_back(index(r, s), index(r + 1, s + 1), index(r, s + 1));
    }
  }
  return mesh;
}

// Distance from p to the cap's sphere (valid above the base plane).
inline double sphereDistance(const Eigen::Vector3d& base_centre, double radius, double height,
                             const Eigen::Vector3d& p) {
  const Eigen::Vector3d sphere_centre = base_centre - Eigen::Vector3d(0, 0, radius - height);
  return std::abs((p - sphere_centre).norm() - radius);
}

}  // namespace ius::perception::testing
