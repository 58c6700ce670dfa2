#pragma once
// Analytic test surfaces with known geometry: a plane (the chart is an exact isometry) and a
// spherical cap (constant curvature, exact signed distance |p - centre| - radius).
// The brain-like dome lives in brain_dome.hpp.
#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

// Rectangle in the plane z = 0, centred at the origin, normal +z.
struct PlaneParams {
  double size_x = 0.2;  // m
  double size_y = 0.2;  // m
  int divisions_x = 40;
  int divisions_y = 40;  // triangles: 2 * divisions_x * divisions_y
};
TriangleMesh makePlane(const PlaneParams& params = {});

// The part of the sphere |p| = radius (centre at the origin) within polar angle cap_angle of +z,
// normals pointing outwards. Ring layout: 6 rings^2 triangles.
struct SphereCapParams {
  double radius = 0.1;     // m
  double cap_angle = 1.0;  // rad, half-angle of the cap about +z
  int rings = 24;
};
TriangleMesh makeSphereCap(const SphereCapParams& params = {});

// The closed ellipsoid (x/a)^2 + (y/b)^2 + (z/c)^2 = 1 centred at the origin, normals pointing
// out, welded (one vertex at each pole): a whole closed organ surface.
struct EllipsoidParams {
  Eigen::Vector3d semi_axes = Eigen::Vector3d(0.07, 0.085, 0.06);  // m, a brain's size
  int rings = 48;                                                  // latitude bands, pole to pole
  int segments = 96;                                               // longitude
};
TriangleMesh makeEllipsoid(const EllipsoidParams& params = {});

}  // namespace ius::geometry
