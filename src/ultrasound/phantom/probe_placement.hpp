#pragma once
// Where a probe stands on the phantom, for simulations without the robot (tests, benches, sweeps
// for compounding): the probe_tcp frame (face centre, z out of the face into the tissue, x along
// the array) in the phantom frame.
#include <Eigen/Geometry>

#include "ultrasound/phantom/phantom.hpp"

namespace ius::ultrasound {

// Straight down (tcp z = -phantom z) with the face centre at `face`, the array along phantom x
// turned by `yaw` about the vertical.
Eigen::Isometry3d probeDown(const Eigen::Vector3d& face, double yaw = 0.0);

// On the phantom's top at (x, y): the axis along the surface normal averaged over +-6 mm (the
// controller's orientation field smooths at that scale), the face `press` into the undeformed
// surface (negative: above it), the array along phantom x turned by `yaw`, then tilted by `tilt`
// about the probe's elevation axis (tcp y).
Eigen::Isometry3d probeOnSurface(const Phantom& phantom, double x, double y, double yaw = 0.0,
                                 double press = 0.003, double tilt = 0.0);

}  // namespace ius::ultrasound
