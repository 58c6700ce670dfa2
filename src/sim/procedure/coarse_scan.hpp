#pragma once
// Phantoms from a real surface for the closed-loop rig (issue 14):
//   - cortexCapRigOptions: the rig on a mesh phantom such as the real cortex cap
//     (data/cortex/cortex_cap.ply), the probe over the level crown near its highest point (the
//     orientation field closest to vertical within 15 mm of it), s1 along +y (anterior:
//     the cap is 91 mm long in y and 56 mm wide in x);
//   - heightFieldScan: the surface as a coarse depth scan from above sees it, a regular grid in
//     (x, y) of `spacing_m` whose heights are the highest hit of a vertical ray; cells with all
//     four corners on the surface become two triangles facing up. With 6 mm spacing it is the
//     coarse real surface of issue 14 item 2 (facets 4x the cap's own).
#include <memory>

#include "geometry/triangle_mesh.hpp"
#include "sim/procedure/closed_loop_rig.hpp"

namespace ius::procedure {

RigOptions cortexCapRigOptions(std::shared_ptr<const geometry::TriangleMesh> cap);

geometry::TriangleMesh heightFieldScan(const geometry::TriangleMesh& mesh, double spacing_m);

}  // namespace ius::procedure
