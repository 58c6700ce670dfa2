#pragma once
// Signed distance of a point (the probe TCP) to a candidate mesh, for the mesh swap policy: is
// the change continuous where the probe is? Off the RT path and before the surface model of the
// candidate exists, so it is brute force over the triangles (a few ms for 100k triangles). The
// sign comes from the summed normals of the triangles that share the closest point (the edge's
// or vertex's pseudo-normal up to weighting), positive outside.
#include <Eigen/Core>

#include "geometry/triangle_mesh.hpp"

namespace ius::apps {

// NaN for an empty mesh.
double signedDistanceToMesh(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& p);

}  // namespace ius::apps
