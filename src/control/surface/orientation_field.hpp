#pragma once
// The orientation field: per-vertex unit normals that set the desired probe orientation, smoothed
// over the probe's footprint. A linear probe face is centimetres long; aligning it to the normal
// of a millimetre-scale sulcus wall is meaningless and, through the position dependence of R_d in
// J_rho, turns every small orientation error into a large tangential force (curvature x K_eps x
// eps). The sign of d and the contact geometry keep the exact mesh; only the orientation uses
// this field. Off the RT path.
#include <Eigen/Core>
#include <vector>

#include "control/surface/surface_chart.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ius::surface {

// Gaussian smoothing of the area-weighted vertex normals with standard deviation `sigma_m`
// (metres, measured along the surface): the normals are splatted on a regular grid in chart
// coordinates (near-isometric, so grid distance ~ geodesic distance), blurred separably and read
// back bilinearly. sigma_m <= 0 returns the input normals unchanged.
std::vector<Eigen::Vector3d> smoothOrientationNormals(const geometry::TriangleMesh& mesh,
                                                      const SurfaceChart& chart,
                                                      const std::vector<Eigen::Vector3d>& normals,
                                                      double sigma_m);

}  // namespace ius::surface
