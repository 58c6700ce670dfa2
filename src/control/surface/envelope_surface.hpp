#pragma once
// The surface a probe face rests on: the upper envelope of the scan region seen along its facing
// direction, with every fold narrower than the face bridged and the result smooth. On a real
// cortex the exact mesh is the wrong surface for the controller: the TCP's closest point jumps
// from crown to crown across every sulcus (a medial-axis discontinuity of d, 20 Nm one-cycle
// torque steps on the ICBM152 cap), and no facet refinement removes that; a 40 x 12 mm face
// cannot follow a 3 mm wide sulcus anyway, it rests on the crowns either side.
//
// Built at ingest, off the RT path: the region is rasterised on a grid of `spacing_m` in the
// plane normal to `facing` (z-buffer: the highest hit along facing), closed morphologically with
// a disc of `bridge_radius_m` (dilate then erode, on the heights and on the coverage mask: gaps
// and holes narrower than the disc are spanned, the rim is not extended), smoothed with a
// Gaussian of `smoothing_m`, and triangulated as a height field facing `facing`. The in-plane
// axes come from `s1_direction`, so the result moves exactly with the mesh under a rigid motion.
// The exact RT query then runs on this mesh's BVH like on any other.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "geometry/triangle_mesh.hpp"

namespace ius::surface {

struct EnvelopeParams {
  double spacing_m = 0.001;
  double bridge_radius_m = 0.006;  // about half the probe face's width
  double smoothing_m = 0.0015;
};

// `facing` and `s1_direction` need not be unit; s1 must not be parallel to facing. Returns an
// error naming the parameter, or the reason no envelope could be built.
std::optional<std::string> buildEnvelope(const geometry::TriangleMesh& region,
                                         const Eigen::Vector3d& facing,
                                         const Eigen::Vector3d& s1_direction,
                                         const EnvelopeParams& params,
                                         geometry::TriangleMesh& envelope);

}  // namespace ius::surface
