#pragma once
// The set-up both perception procedures share (the sim scan at planned poses and the live scan
// through ius-control): the survey camera pose, the fusion ROI from the localised marker quad,
// and the obstacle the orbit keeps clear of.
#include <Eigen/Geometry>

#include "perception/fusion/fusion_roi.hpp"
#include "perception/localise/marker_plane.hpp"
#include "perception/views/view_planner.hpp"

namespace ius::perception {

// The camera setback_m behind (along -x) and height_m above target, looking at it.
Eigen::Isometry3d surveyCameraPose(const Eigen::Vector3d& target, double height_m,
                                   double setback_m);

// The marker quad shrunk to the markers' inner edges (the markers of marker_size_m lie around
// the phantom), with the bounds' height above the plane.
TsdfRoi fusionRoiFromMarkers(const PlaneEstimate& plane, double marker_size_m, RoiBounds bounds);

// The table plane and the fusion ROI's box (the phantom lies inside it).
Obstacles roiObstacles(const PlaneEstimate& plane, const TsdfRoi& roi);

}  // namespace ius::perception
