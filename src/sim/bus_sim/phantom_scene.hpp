#pragma once
// The work cell the simulator holds: the brain dome on the table at the pose perception uses
// (base_T_phantom), and an arm posture with the probe just above the dome's crown, aligned with
// the surface, as after the approach of a real procedure.
#include <Eigen/Geometry>

#include "board/board.hpp"
#include "control/model/model.hpp"
#include "control/surface/surface_model.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ius::sim {

struct PhantomScene {
  geometry::TriangleMesh mesh;  // in the base frame
  // A level gyrus crown near the top (base frame): the closest point from above is right below.
  Eigen::Vector3d crown = Eigen::Vector3d::Zero();
};

// perception's sim work cell: the dome centred at (0.5, 0, 0) on the table.
Eigen::Isometry3d defaultBaseTPhantom();
PhantomScene makeDomeScene(const Eigen::Isometry3d& base_T_phantom, int rings = 40);

// Damped least-squares IK for the probe_tcp frame: position `target`, the probe axis (tcp z)
// along `axis` with the least rotation from the orientation at `seed` (the board's posture
// points the probe straight down). Throws std::runtime_error when it does not converge.
model::JointVector postureWithTcpAt(const model::Model& robot, const Eigen::Vector3d& target,
                                    const Eigen::Vector3d& axis, const model::JointVector& seed);
// The posture with the probe `height` above the surface point closest to `near`, its axis along
// the surface's interpolated -normal there (what the controller aligns it with).
model::JointVector postureAboveSurface(const model::Model& robot, const surface::SurfaceModel& s,
                                       const Eigen::Vector3d& near, double height,
                                       const model::JointVector& seed);

}  // namespace ius::sim
