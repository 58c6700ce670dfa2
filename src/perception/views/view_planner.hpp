#pragma once
// Camera views for the capture orbit and the joint-space moves that reach them.
//
// A view puts the camera's z-axis through the plane centre, tilted from the normal by tilt_deg, at
// distance_m, and orbits about the normal through `views` azimuths. Each view is solved by damped
// least-squares IK on the robot model (joint limits enforced by clamping, posture pulled toward
// mid-range in the null space). Unreachable views are skipped and reported. The trajectory is the
// sequence of reachable joint configurations; every straight joint-space segment between them is
// sampled and checked to keep the arm's frames above the table and out of the phantom's box.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "control/model/model.hpp"

namespace ius::perception {

struct IkOptions {
  int max_iterations = 300;
  double damping = 0.05;
  double position_tolerance_m = 1e-4;
  double rotation_tolerance_rad = 1e-3;
  double limit_margin_rad = 0.02;
  double nullspace_gain = 0.1;
};

struct IkResult {
  model::JointVector q = model::JointVector::Zero();
  bool converged = false;
  double position_error_m = 0.0;
  double rotation_error_rad = 0.0;
  int iterations = 0;
};

// Solves base_T_frame(q) = target from q_seed.
IkResult solveIk(const model::Model& model, model::Data& data, model::FrameIndex frame,
                 const Eigen::Isometry3d& target, const model::JointVector& q_seed,
                 const IkOptions& options = {});

struct ViewPlanOptions {
  double tilt_deg = 45.0;
  double distance_m = 0.30;
  int views = 12;
  double clearance_m = 0.02;  // from the table and the phantom's box
  int samples_per_segment = 20;
  IkOptions ik;
  // Tried in turn when IK fails from the previous view and from q_start (e.g. the board's
  // posture): DLS IK can stall at a joint limit from a far seed.
  std::vector<model::JointVector> extra_ik_seeds;
  // Rolls about the optical axis tried in turn (fusion does not care about the roll, the arm's
  // joint limits do): the first roll and seed whose IK converges and whose move is clear wins.
  std::vector<double> roll_candidates_deg = {0, 30, -30, 60, -60, 90, -90, 135, -135, 180};
};

struct PlannedView {
  double azimuth_rad = 0.0;
  Eigen::Isometry3d base_T_camera = Eigen::Isometry3d::Identity();
  model::JointVector q = model::JointVector::Zero();
  bool reachable = false;
  std::string reason;  // why a view was skipped
};

struct ViewPlan {
  std::vector<PlannedView> views;             // all, reachable or not
  std::vector<model::JointVector> waypoints;  // start, then each reachable view, in order
  std::vector<std::string> skipped;           // one line per skipped view or blocked segment
};

// The camera pose (optical frame) of one orbit view; x-axis along the orbit's tangent (before
// any roll the planner adds).
Eigen::Isometry3d orbitCameraPose(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                                  double tilt_rad, double distance_m, double azimuth_rad);

struct Obstacles {
  Eigen::Vector3d table_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d table_normal = Eigen::Vector3d::UnitZ();
  Eigen::AlignedBox3d phantom_box;  // base frame
};

// True if every sampled configuration keeps the checked frames clear; `why` names the first hit.
bool segmentClear(const model::Model& model, model::Data& data, const model::JointVector& a,
                  const model::JointVector& b, const Obstacles& obstacles, double clearance_m,
                  int samples, std::string* why = nullptr);

ViewPlan planOrbit(const model::Model& model, const std::string& camera_frame,
                   const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                   const Obstacles& obstacles, const model::JointVector& q_start,
                   const ViewPlanOptions& options = {});

}  // namespace ius::perception
