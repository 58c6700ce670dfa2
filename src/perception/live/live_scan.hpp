#pragma once
// The perception procedure on a live arm, the same on every board: ius-perception moves the arm
// through ius-control (ArmMotion over a RobotLink) and takes each frame's camera pose from the
// robot-state history at the frame's time:
//   localise:    move to the survey pose (looking down at the expected work cell), rest,
//                capture, detect the ArUco plane;
//   reconstruct: plan the orbit (tilt 45 deg, 0.30 m about the normal: planOrbit), and for each
//                reached view move there, rest, capture; a frame whose time has no bracketing
//                robot-state samples within the history's gap (50 ms) is dropped and counted;
//                the rest are fused (TSDF over the marker-quad ROI), iso-surfaced and cleaned as
//                runSimScan does.
// Pose of a frame: FK of the interpolated q, times the board's camera mount (robot.frames.camera).
// The frames come from a FrameCapture (simulated or V4L2): this code does not know which.
// progress(phase, pct, text) is called as each step ends. Every failure throws LiveScanError
// naming the phase; the arm is then at rest (a refused move moved nothing; a move that does
// not settle is ended with `hold`).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "board/board.hpp"
#include "perception/core/mesh.hpp"
#include "perception/fusion/coloured_mesh.hpp"
#include "perception/fusion/fusion_roi.hpp"
#include "perception/fusion/mesh_cleaning.hpp"
#include "perception/fusion/mesh_error.hpp"
#include "perception/fusion/tsdf_volume.hpp"
#include "perception/live/arm_motion.hpp"
#include "perception/live/frame_capture.hpp"
#include "perception/localise/marker_plane.hpp"
#include "perception/scene/sim_scene.hpp"
#include "perception/scene/sim_work_cell.hpp"
#include "perception/views/view_planner.hpp"

namespace ius::perception {

struct LiveScanOptions {
  WorkCellParams work_cell;  // base_T_phantom: where the survey looks
  double survey_height_m = 0.42;
  double survey_setback_m = 0.12;
  ViewPlanOptions views;  // tilt 45 deg, 0.30 m, 12 views by default
  TsdfOptions tsdf = [] {
    TsdfOptions t;
    t.carve_free_space = true;
    t.integrate_color = true;
    t.max_depth_m = 0.8;
    return t;
  }();
  RoiBounds roi;
  int triangle_budget = 100000;
  double table_band_m = 0.002;
  std::uint64_t seed = 1;
  double pre_capture_dwell_s = 0.01;  // at rest before each capture (the exposure's history)
  int survey_capture_attempts = 3;
};

using ProgressFn = std::function<void(const std::string& phase, int pct, const std::string& text)>;

struct LiveScanResult {
  PlaneEstimate plane;
  bool has_ground_truth = false;
  Eigen::Vector3d true_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d true_normal = Eigen::Vector3d::UnitZ();
  double centre_error_m = 0.0;
  double normal_error_deg = 0.0;
  ViewPlan plan;
  std::vector<MoveRecord> moves;  // survey first, then each view
  int frames_fused = 0;
  int frames_dropped = 0;
  TsdfRoi roi;
  int raw_triangles = 0;
  CleaningReport cleaning;
  Mesh mesh;               // base frame
  VertexColours mesh_rgb;  // per vertex (empty without colour)
  MeshErrorReport error;   // against the ground truth (has_ground_truth only)
  // Controller time (s: robot-state cycle / rate; simulated time on the sim board) at the start,
  // after localisation and after the reconstruction; wall seconds of each.
  double link_start_s = 0.0, localise_end_s = 0.0, reconstruct_end_s = 0.0;
  double localise_wall_s = 0.0, reconstruct_wall_s = 0.0;
  std::string capture_source;
  std::string report() const;
};

// `ground_truth`: the simulated scene (plane and mesh errors), or nullptr on a real board.
LiveScanResult runLiveScan(const board::Board& board, const model::Model& robot, ArmMotion& arm,
                           FrameCapture& camera, const LiveScanOptions& options,
                           const ProgressFn& progress, const SimScene* ground_truth = nullptr);

// The survey's camera pose: `height` above `target`, set back along -x, looking at it.
Eigen::Isometry3d surveyCameraPose(const Eigen::Vector3d& target, double height_m,
                                   double setback_m);

}  // namespace ius::perception
