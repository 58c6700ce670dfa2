#pragma once
// The whole perception procedure on the simulated work cell, as ius-perception runs it:
//   1. survey: the arm looks down at the work cell; the plane is localised from that frame;
//   2. views: the orbit about the plane's normal is planned (IK, skipped views reported);
//   3. capture: a frame is rendered at each reached joint pose;
//   4. fusion: TSDF over the marker-quad ROI (carving free space, with colour and a depth
//      cut-off), iso-surface, cleaning to the triangle budget; the mesh passes the control side's
//      validation and the topology part of its plausibility check.
// The renderer uses the TRUE camera pose (FK of q, times the board's camera mount, times
// mount_error: a hand-eye error); localisation and fusion use what the pipeline believes (FK
// times the board's mount), as on the real system. The result carries the error against the
// ground-truth phantom.
#include <cstdint>
#include <string>
#include <vector>

#include "board/board.hpp"
#include "perception/core/mesh.hpp"
#include "perception/fusion/coloured_mesh.hpp"
#include "perception/fusion/fusion_roi.hpp"
#include "perception/fusion/mesh_cleaning.hpp"
#include "perception/fusion/mesh_error.hpp"
#include "perception/fusion/tsdf_volume.hpp"
#include "perception/localise/marker_plane.hpp"
#include "perception/scene/sim_work_cell.hpp"
#include "perception/views/view_planner.hpp"

namespace ius::perception {

struct SimScanOptions {
  WorkCellParams work_cell;
  Eigen::Isometry3d mount_error = Eigen::Isometry3d::Identity();
  // The survey view: camera this far above the work cell's expected centre, set back along -x.
  double survey_height_m = 0.42;
  double survey_setback_m = 0.12;
  ViewPlanOptions views;  // tilt 45 deg, 0.30 m, 12 views by default
  // 1 mm voxels; free-space carving on (grazing views), colour fused; depth beyond the cut-off
  // (the room behind the work cell) is not fused.
  TsdfOptions tsdf = [] {
    TsdfOptions t;
    t.carve_free_space = true;
    t.integrate_color = true;
    t.max_depth_m = 0.8;
    return t;
  }();
  RoiBounds roi;  // height bound above the plane
  int triangle_budget = 100000;
  double table_band_m = 0.002;
  std::uint64_t seed = 1;
  int render_threads = 2;
};

struct SimScanResult {
  PlaneEstimate plane;
  Eigen::Vector3d true_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d true_normal = Eigen::Vector3d::UnitZ();
  double centre_error_m = 0.0;
  double normal_error_deg = 0.0;
  ViewPlan plan;
  int frames_fused = 0;
  TsdfRoi roi;
  int raw_triangles = 0;
  CleaningReport cleaning;
  Mesh mesh;               // base frame
  VertexColours mesh_rgb;  // per vertex of mesh, from the fused colour (empty without colour)
  MeshErrorReport error;   // against the ground-truth phantom, above the table band
  std::string report() const;
};

// Throws std::invalid_argument (board without camera/markers/camera frame), LocalisationError
// (markers not seen from the survey pose) or std::runtime_error (survey pose unreachable, no
// view reachable).
SimScanResult runSimScan(const board::Board& board, const SimScanOptions& options = {});

}  // namespace ius::perception
