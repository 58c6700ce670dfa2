#pragma once
// Gaussian smoothing of a per-vertex tangent field over the mesh's vertices in space: each
// vertex's value becomes the Gaussian-weighted (sigma) mean of the values within 3 sigma,
// projected back on the vertex's tangent plane (its normal) and normalised. A chart direction
// built per vertex from its one ring of triangles carries the mesh's facet noise (a perceived
// mesh's 0.1 mm roughness turns it by degrees from vertex to vertex, and the probe's yaw about
// the normal follows it); over a few millimetres the true direction field barely turns.
// Off the RT path (at ingest); O(vertices x neighbours) with a uniform grid.
#include <vector>

#include <Eigen/Core>

namespace ius::surface {

// values and normals per vertex (normals unit); sigma_m <= 0 leaves values unchanged. A vertex
// whose smoothed value vanishes in its tangent plane keeps its own value.
void smoothTangentField(const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<Eigen::Vector3d>& normals, double sigma_m,
                        std::vector<Eigen::Vector3d>& values);

}  // namespace ius::surface
