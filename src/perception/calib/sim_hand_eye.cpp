#include "perception/calib/sim_hand_eye.hpp"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "control/model/model_builder.hpp"
#include "perception/core/pose.hpp"
#include "perception/scene/rgbd_renderer.hpp"
#include "perception/views/view_planner.hpp"

namespace ius::perception {
namespace {

// A tiny triangle under the table: the scene needs a phantom mesh, the board scene has none.
Mesh hiddenPhantom(const Eigen::Isometry3d& base_T_board) {
  Mesh m;
  m.vertices = {base_T_board * Eigen::Vector3d(0, 0, -0.5),
                base_T_board * Eigen::Vector3d(0.001, 0, -0.5),
                base_T_board * Eigen::Vector3d(0, 0.001, -0.5)};
  m.triangles.emplace_back(0, 1, 2);
  return m;
}

}  // namespace

HandEyeCapture captureHandEyeSim(const board::Board& board, const HandEyeSimOptions& o) {
  if (!board.camera) throw std::invalid_argument("board has no sensors.camera section");
  const board::ToolFrame* camera_frame = board.frame("camera");
  if (!camera_frame) throw std::invalid_argument("board has no robot.frames.camera");
  if (o.poses < 3)
    throw std::invalid_argument("poses = " + std::to_string(o.poses) + " (need >= 3)");
  validateBoard(o.board);

  HandEyeCapture capture;
  capture.nominal_flange_T_camera.linear() = model::rotationFromRpy(camera_frame->on_flange.rpy);
  capture.nominal_flange_T_camera.translation() = camera_frame->on_flange.xyz;
  capture.true_flange_T_camera = capture.nominal_flange_T_camera * o.mount_error;

  SceneConfig scene_config;
  scene_config.table_point = o.base_T_board.translation();
  scene_config.table_normal = o.base_T_board.linear().col(2);
  scene_config.dictionary = o.board.dictionary;
  scene_config.marker_size_m = o.board.marker_size_m;
  scene_config.markers = placeBoard(o.board, o.base_T_board);
  scene_config.phantom = hiddenPhantom(o.base_T_board);
  const SimScene scene(scene_config);
  const CameraIntrinsics k = intrinsicsFromBoard(*board.camera);
  RenderOptions render_options;
  render_options.threads = o.render_threads;
  render_options.marker_supersampling = o.marker_supersampling;
  const RgbdRenderer renderer(scene, k, noiseFromBoard(*board.camera), render_options);

  const model::Model robot = model::buildModel(board);
  const model::FrameIndex cam = model::frameIndex(robot, "camera");
  model::Data data;
  model::JointVector seed = board.gains.nullspace.posture;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> joint_noise(0.0, o.joint_noise_rad);

  const Eigen::Vector3d centre = o.base_T_board.translation();
  const Eigen::Vector3d normal = o.base_T_board.linear().col(2);
  double reprojection_sum = 0.0;
  for (int i = 0; i < o.poses; ++i) {
    // Spread azimuth, tilt, distance and roll so the rotations between poses have varied axes.
    const double f = o.poses > 1 ? double(i) / (o.poses - 1) : 0.0;
    const double azimuth = 2.0 * M_PI * i / o.poses;
    const double tilt =
        (o.tilt_min_deg + (o.tilt_max_deg - o.tilt_min_deg) * ((i % 3) / 2.0)) * M_PI / 180.0;
    const double distance = o.distance_min_m + (o.distance_max_m - o.distance_min_m) * f;
    const double roll =
        o.roll_max_deg * (i % 2 ? 1.0 : -1.0) * (0.5 + 0.5 * ((i / 2) % 2)) * M_PI / 180.0;
    const Eigen::Isometry3d target = orbitCameraPose(centre, normal, tilt, distance, azimuth) *
                                     Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ());
    IkResult ik = solveIk(robot, data, cam, target, seed);
    if (!ik.converged) ik = solveIk(robot, data, cam, target, board.gains.nullspace.posture);
    std::ostringstream why;
    why << "pose " << i << " (azimuth " << azimuth * 180 / M_PI << " deg, tilt "
        << tilt * 180 / M_PI << " deg, roll " << roll * 180 / M_PI << " deg): ";
    if (!ik.converged) {
      capture.skipped.push_back(why.str() + "IK did not converge");
      continue;
    }
    seed = ik.q;
    model::forwardKinematics(robot, data, ik.q);
    const Eigen::Isometry3d base_T_camera_true =
        toIsometry(model::framePose(robot, data, cam)) * o.mount_error;
    const RenderedFrame frame = renderer.render(base_T_camera_true, o.seed * 1000 + i);
    const BoardPose seen = estimateBoardPose(frame.color, k, o.board);
    if (!seen.ok()) {
      capture.skipped.push_back(why.str() + seen.error);
      continue;
    }
    model::JointVector q_read = ik.q;
    for (int j = 0; j < model::kDof; ++j) q_read[j] += joint_noise(rng);
    model::forwardKinematics(robot, data, q_read);
    HandEyeSample sample;
    sample.base_T_flange =
        toIsometry(model::framePose(robot, data, cam)) * capture.nominal_flange_T_camera.inverse();
    sample.camera_T_board = seen.camera_T_board;
    capture.samples.push_back(sample);
    reprojection_sum += seen.reprojection_rms_px;
  }
  if (!capture.samples.empty())
    capture.mean_reprojection_rms_px = reprojection_sum / double(capture.samples.size());
  return capture;
}

}  // namespace ius::perception
