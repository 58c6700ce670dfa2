#pragma once
// Iso-surface (tsdf = 0) extraction from a TsdfVolume by marching tetrahedra: each cube splits
// into the six Kuhn tetrahedra along its main diagonal, which tile the grid consistently, so the
// mesh is crack-free with vertices exactly on the interpolated zero crossings. It is the marching
// cubes family's table-free member; it yields about twice the triangles of marching cubes, which
// the decimation step (mesh_cleaning) absorbs. Only cubes whose 8 corners were observed
// (weight >= min_weight) produce triangles. Triangles face the positive (free-space) side.
#include "perception/core/mesh.hpp"
#include "perception/fusion/tsdf_volume.hpp"

namespace ius::perception {

Mesh extractSurface(const TsdfVolume& volume, float min_weight = 1.0f);

}  // namespace ius::perception
