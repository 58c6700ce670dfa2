#pragma once
// Taubin's lambda|mu smoothing (Taubin, SIGGRAPH 1995): alternating umbrella steps with a
// positive and a slightly larger negative factor, a low-pass filter on the vertex positions that
// does not shrink the surface as plain Laplacian smoothing does. A fused RGB-D mesh carries
// about 0.1 mm of noise on 1 mm facets, which turns its facet normals by several degrees from
// one triangle to the next: the controller's closest point, chart coordinates and d then jitter
// from cycle to cycle while the probe slides over it. A few iterations remove that roughness
// and leave the tissue's shape (folds of centimetres) as it is. Boundary vertices stay fixed;
// the topology is unchanged.
#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

struct TaubinParams {
  int iterations = 8;   // lambda and mu steps each
  double lambda = 0.5;  // > 0
  double mu = -0.53;    // < -lambda (pass-band k = 1/lambda + 1/mu ~ 0.11)
};

void taubinSmooth(TriangleMesh& mesh, const TaubinParams& params = {});

}  // namespace ius::geometry
