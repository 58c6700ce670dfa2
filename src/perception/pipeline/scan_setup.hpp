#pragma once
// What both perception procedures share (the sim scan at planned poses and the live scan
// through ius-control): the survey camera pose, the fusion ROI from the localised marker quad,
// the obstacle the orbit keeps clear of, and the mesh made from the fused volume.
#include <Eigen/Geometry>

#include "perception/fusion/coloured_mesh.hpp"
#include "perception/fusion/fusion_roi.hpp"
#include "perception/fusion/mesh_cleaning.hpp"
#include "perception/fusion/mesh_error.hpp"
#include "perception/fusion/tsdf_volume.hpp"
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

struct FusedMesh {
  int raw_triangles = 0;  // marching cubes' output
  CleaningReport cleaning;
  Mesh mesh;               // cleaned: the phantom above the table band, within the budget
  VertexColours mesh_rgb;  // per vertex, from the fused colour (empty without colour)
};

// Marching cubes over the volume, then the phantom cleaning against the localised plane.
FusedMesh meshFromVolume(const TsdfVolume& volume, const PlaneEstimate& plane, double voxel_m,
                         double table_band_m, int triangle_budget);

// The mesh against the ground-truth phantom, over the part more than 3 mm above the true plane.
MeshErrorReport errorAboveTable(const Mesh& mesh, const Mesh& phantom,
                                const Eigen::Vector3d& true_centre,
                                const Eigen::Vector3d& true_normal);

}  // namespace ius::perception
