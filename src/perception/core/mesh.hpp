#pragma once
// Perception produces and consumes the project's shared triangle mesh (metres, counter-clockwise
// triangles seen from outside).
#include "geometry/triangle_mesh.hpp"

namespace ius::perception {

using Mesh = geometry::TriangleMesh;

}  // namespace ius::perception
