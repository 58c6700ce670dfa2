#pragma once
// The probe face the orientation field averages over (orientation_field.hpp,
// boxAveragedOrientationNormals and faceAveragedOrientationNormals), as SurfaceBuildParams carries
// it from the board's scan section.
#include <Eigen/Core>

namespace ius::surface {

// The probe face for faceAveragedOrientationNormals: a length_m x width_m rectangle (the probe's
// array along length) whose length axis is length_direction (base frame, like
// ChartParams::s1_direction: the probe x axis at the scan's yaw, which the robot's posture
// fixes) at the chart origin. From there the face keeps its angle psi to the chart's local s1
// direction, as the controller holds the probe (x = cos psi t1 - sin psi t2), so a rigid motion
// of the mesh and of the placement (origin, s1 and this direction) leaves the field unchanged.
struct FaceFootprint {
  // How the face meets the tissue. kArea: the surface's own normals, area-weighted, averaged over
  // the face's rectangle on the chart (boxAveragedOrientationNormals: one 2-D pass, milliseconds;
  // what the face-averaged truth of a height field measures). kResting: the normals of the exact
  // tissue's closest points to a face resting on it (faceAveragedOrientationNormals: over a fold
  // the face touches the crowns, not the sulcus floor; closest-point queries, seconds).
  enum class Model { kArea, kResting };
  Model model = Model::kArea;
  double length_m = 0.0;
  double width_m = 0.0;
  Eigen::Vector3d length_direction = Eigen::Vector3d::UnitX();
  // How deep the face sits below the surface (the contact's -d_d): over a fold the closest
  // points from a face 1 mm in are not those from a face resting on the crowns.
  double depth_m = 0.0;
  bool enabled() const { return length_m > 0.0 && width_m > 0.0; }
};

}  // namespace ius::surface
