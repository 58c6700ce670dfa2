#pragma once
// Which probe-speed limit holds at a configuration (board::FreeSpaceSpeed): the free-space speed
// where the probe tip and the camera are both farther than the clearance from the tissue box,
// the probe speed (the contact-scale limit) everywhere else, and everywhere on a board without
// free_space. One function for the safety monitor's watch and for every planner that times a
// move against it (ControlCore's move check, perception's live moves), so they cannot disagree.
//
// Planners check their moves at samples: sampledPathLimit adds kPlanningClearanceM and half the
// distance to the farther neighbouring sample to the clearance, so the path between two samples,
// which stays within that distance of one of them, is held to the limit the monitor will apply.
// Allocation-free.
#include <Eigen/Core>

#include "board/board.hpp"

namespace ius::safety {

// The planners' extra clearance beyond the sample spacing (tracking error, the chord).
inline constexpr double kPlanningClearanceM = 0.01;

// Distance from p to the axis-aligned box [min, max] (0 inside it).
double distanceToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& min,
                     const Eigen::Vector3d& max) noexcept;

// The limit for the probe tip at `tcp` with the camera at `camera` (nullptr: no camera).
double probeSpeedLimitAt(const board::Limits& limits, const Eigen::Vector3d& tcp,
                         const Eigen::Vector3d* camera, double planning_clearance_m = 0.0) noexcept;

// The limit at sample k of a path sampled at `count` points (tcp[i], camera[i]; camera may be
// nullptr), with the planners' clearance (above) over the neighbours k - stride and k + stride:
// a planner sampling `stride` times as finely as the check passes that stride, so at the check's
// samples it applies the check's limit exactly, and elsewhere one at least as strict.
double sampledPathLimit(const board::Limits& limits, const Eigen::Vector3d* tcp,
                        const Eigen::Vector3d* camera, int count, int k, int stride = 1) noexcept;

}  // namespace ius::safety
