#include "perception/pipeline/sim_scan.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "control/model/model_builder.hpp"
#include "perception/core/pose.hpp"
#include "perception/fusion/marching_cubes.hpp"
#include "perception/pipeline/scan_setup.hpp"
#include "perception/scene/rgbd_renderer.hpp"

namespace ius::perception {
namespace {}  // namespace

SimScanResult runSimScan(const board::Board& board, const SimScanOptions& o) {
  if (!board.camera) throw std::invalid_argument("board has no sensors.camera section");
  if (!board.markers) throw std::invalid_argument("board has no sensors.markers section");
  SimScanResult result;
  const SimScene scene(simWorkCell(board, o.work_cell));
  const CameraIntrinsics k = intrinsicsFromBoard(*board.camera);
  RenderOptions render_options;
  render_options.threads = o.render_threads;
  const RgbdRenderer renderer(scene, k, noiseFromBoard(*board.camera), render_options);
  result.true_centre = scene.markerCentre();
  result.true_normal = scene.config().table_normal;

  const model::Model robot = model::buildModel(board);
  const model::FrameIndex cam = model::frameIndex(robot, "camera");
  if (cam < 0) throw std::invalid_argument("board has no robot.frames.camera");
  model::Data data;
  // Renders what the camera really sees at q; the frame carries the pose the pipeline believes.
  auto capture = [&](const model::JointVector& q, std::uint64_t seed) {
    model::forwardKinematics(robot, data, q);
    const Eigen::Isometry3d believed = toIsometry(model::framePose(robot, data, cam));
    const RenderedFrame r = renderer.render(believed * o.mount_error, seed);
    return RgbdFrame{r.color, r.depth, board.camera->depth_unit_m, 0.0, believed};
  };

  // 1. Survey and localisation.
  const Eigen::Vector3d guess = o.work_cell.base_T_phantom.translation();
  const model::JointVector posture = board.gains.nullspace.posture;
  const IkResult survey =
      solveIk(robot, data, cam, surveyCameraPose(guess, o.survey_height_m, o.survey_setback_m),
              posture, o.views.ik);
  if (!survey.converged) {
    std::ostringstream m;
    m << "survey pose unreachable (IK position error " << survey.position_error_m * 1e3 << " mm)";
    throw std::runtime_error(m.str());
  }
  const MarkerPlaneLocaliser localiser(k, markerOptionsFromBoard(*board.markers));
  result.plane = localiser.localise(capture(survey.q, o.seed * 1000));
  result.centre_error_m = (result.plane.centre - result.true_centre).norm();
  result.normal_error_deg =
      std::acos(std::min(1.0, result.plane.normal.dot(result.true_normal))) * 180.0 / M_PI;

  // 2. The fusion ROI: the marker quad shrunk to the markers' inner edges.
  result.roi = fusionRoiFromMarkers(result.plane, board.markers->size_m, o.roi);

  // 3. Views, clear of the table and of the ROI box.
  ViewPlanOptions view_options = o.views;
  view_options.extra_ik_seeds.push_back(posture);
  result.plan = planOrbit(robot, "camera", result.plane.centre, result.plane.normal,
                          roiObstacles(result.plane, result.roi), survey.q, view_options);
  if (result.plan.waypoints.size() < 2) {
    throw std::runtime_error("no orbit view reachable: " +
                             (result.plan.skipped.empty() ? "" : result.plan.skipped.front()));
  }

  // 4. Capture and fuse.
  TsdfVolume volume(result.roi, o.tsdf);
  for (size_t i = 1; i < result.plan.waypoints.size(); ++i) {
    RgbdFrame frame = capture(result.plan.waypoints[i], o.seed * 1000 + i);
    frame.timestamp_s = double(i);
    volume.integrate(frame, k);
    ++result.frames_fused;
  }
  FusedMesh fused =
      meshFromVolume(volume, result.plane, o.tsdf.voxel_m, o.table_band_m, o.triangle_budget);
  result.raw_triangles = fused.raw_triangles;
  result.cleaning = fused.cleaning;
  result.mesh = std::move(fused.mesh);
  result.mesh_rgb = std::move(fused.mesh_rgb);
  result.error =
      errorAboveTable(result.mesh, scene.config().phantom, result.true_centre, result.true_normal);
  return result;
}

std::string SimScanResult::report() const {
  std::ostringstream s;
  s.precision(4);
  s << "plane: centre [" << plane.centre.transpose() << "] m, normal [" << plane.normal.transpose()
    << "], corner residual rms " << plane.rms_residual_m * 1e3 << " mm\n";
  s << "plane vs ground truth: centre " << centre_error_m * 1e3 << " mm, normal "
    << normal_error_deg << " deg\n";
  const int reached = static_cast<int>(plan.waypoints.size()) - 1;
  s << "views: " << reached << " reached, " << plan.views.size() - size_t(reached) << " skipped; "
    << frames_fused << " frames fused\n";
  for (const auto& why : plan.skipped) s << "  skipped: " << why << "\n";
  s << "mesh: " << mesh.triangles.size() << " triangles, " << mesh.vertices.size()
    << " vertices (raw " << raw_triangles << "); " << cleaning.summary() << "\n";
  s << "mesh vs ground truth: rms " << error.rms_m * 1e3 << " mm, p95 " << error.p95_m * 1e3
    << " mm, max " << error.max_m * 1e3 << " mm, coverage(2 mm) " << error.coverage * 100 << " %\n";
  return s.str();
}

}  // namespace ius::perception
