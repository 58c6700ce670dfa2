#include "geometry/mesh_generators.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/ring_disk.hpp"

namespace ius::geometry {

TriangleMesh makePlane(const PlaneParams& params) {
  TriangleMesh mesh;
  const int nx = params.divisions_x;
  const int ny = params.divisions_y;
  if (nx < 1 || ny < 1) return mesh;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      mesh.vertices.emplace_back(params.size_x * (static_cast<double>(i) / nx - 0.5),
                                 params.size_y * (static_cast<double>(j) / ny - 0.5), 0.0);
    }
  }
  const auto index = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      // Alternate the diagonal so the mesh has no preferred direction.
      if ((i + j) % 2 == 0) {
        mesh.triangles.emplace_back(index(i, j), index(i + 1, j), index(i + 1, j + 1));
        mesh.triangles.emplace_back(index(i, j), index(i + 1, j + 1), index(i, j + 1));
      } else {
        mesh.triangles.emplace_back(index(i, j), index(i + 1, j), index(i, j + 1));
        mesh.triangles.emplace_back(index(i + 1, j), index(i + 1, j + 1), index(i, j + 1));
      }
    }
  }
  return mesh;
}

TriangleMesh makeSphereCap(const SphereCapParams& params) {
  const double cap_angle = params.cap_angle;
  // Rings evenly spaced in polar angle, so edges are evenly long on the sphere.
  TriangleMesh mesh = makeRingDisk(params.rings, [cap_angle](double f) { return f; });
  for (auto& v : mesh.vertices) {
    const double polar = cap_angle * v.head<2>().norm();
    const double azimuth = std::atan2(v.y(), v.x());
    v = params.radius * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                        std::sin(polar) * std::sin(azimuth), std::cos(polar));
  }
  return mesh;
}

TriangleMesh makeEllipsoid(const EllipsoidParams& params) {
  TriangleMesh mesh;
  const int rings = std::max(params.rings, 2), segments = std::max(params.segments, 3);
  mesh.vertices.emplace_back(0.0, 0.0, params.semi_axes.z());  // north pole
  for (int r = 1; r < rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2.0 * M_PI * s / segments;
      mesh.vertices.emplace_back(params.semi_axes.x() * std::sin(theta) * std::cos(phi),
                                 params.semi_axes.y() * std::sin(theta) * std::sin(phi),
                                 params.semi_axes.z() * std::cos(theta));
    }
  }
  const int south = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.0, 0.0, -params.semi_axes.z());
  auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    mesh.triangles.emplace_back(0, ring(1, s), ring(1, s + 1));
    mesh.triangles.emplace_back(south, ring(rings - 1, s + 1), ring(rings - 1, s));
  }
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      mesh.triangles.emplace_back(ring(r, s), ring(r + 1, s), ring(r + 1, s + 1));
      mesh.triangles.emplace_back(ring(r, s), ring(r + 1, s + 1), ring(r, s + 1));
    }
  }
  return mesh;
}

}  // namespace ius::geometry
