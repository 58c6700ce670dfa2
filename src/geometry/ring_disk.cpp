#include "geometry/ring_disk.hpp"

#include <cmath>
#include <numbers>

namespace ius::geometry {

TriangleMesh makeRingDisk(int rings, const std::function<double(double)>& ring_radius) {
  TriangleMesh mesh;
  if (rings < 1) return mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(1 + 3 * rings * (rings + 1)));
  mesh.triangles.reserve(static_cast<std::size_t>(6 * rings * rings));
  mesh.vertices.emplace_back(0.0, 0.0, 0.0);
  int previous_start = 0;
  int previous_count = 1;
  for (int i = 1; i <= rings; ++i) {
    const double radius = ring_radius(static_cast<double>(i) / rings);
    const int start = static_cast<int>(mesh.vertices.size());
    const int count = 6 * i;
    for (int k = 0; k < count; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / count;
      mesh.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 0.0);
    }
    if (previous_count == 1) {
      for (int b = 0; b < count; ++b) {
        mesh.triangles.emplace_back(0, start + b, start + (b + 1) % count);
      }
    } else {
      // Merge the two rings by angle: advance on whichever ring has the nearer next vertex.
      int a = 0;
      int b = 0;
      while (a < previous_count || b < count) {
        const double next_inner = static_cast<double>(a + 1) / previous_count;
        const double next_outer = static_cast<double>(b + 1) / count;
        const int inner = previous_start + a % previous_count;
        const int outer = start + b % count;
        if (b < count && (a == previous_count || next_outer <= next_inner)) {
          mesh.triangles.emplace_back(inner, outer, start + (b + 1) % count);
          ++b;
        } else {
          mesh.triangles.emplace_back(inner, outer, previous_start + (a + 1) % previous_count);
          ++a;
        }
      }
    }
    previous_start = start;
    previous_count = count;
  }
  return mesh;
}

int ringsForTriangleCount(int triangles) {
  int rings = 1;
  while (6 * rings * rings < triangles) ++rings;
  return rings;
}

}  // namespace ius::geometry
