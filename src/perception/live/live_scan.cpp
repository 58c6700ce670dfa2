#include "perception/live/live_scan.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "perception/core/pose.hpp"
#include "perception/fusion/marching_cubes.hpp"
#include "perception/live/live_error.hpp"
#include "perception/pipeline/scan_setup.hpp"

namespace ius::perception {
namespace {

double wallNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Runs `step`, turning every failure into a LiveScanError of `phase`.
template <typename Step>
auto inPhase(const std::string& phase, Step&& step) -> decltype(step()) {
  try {
    return step();
  } catch (const LiveScanError&) {
    throw;
  } catch (const std::exception& e) {
    throw LiveScanError(phase, e.what());
  }
}

std::string viewText(size_t i, size_t n) {
  return "view " + std::to_string(i) + "/" + std::to_string(n);
}

}  // namespace

LiveScanResult runLiveScan(const board::Board& board, const model::Model& robot, ArmMotion& arm,
                           FrameCapture& camera, const LiveScanOptions& o,
                           const ProgressFn& progress, const SimScene* ground_truth) {
  if (!board.camera) throw LiveScanError("localise", "board has no sensors.camera section");
  if (!board.markers) throw LiveScanError("localise", "board has no sensors.markers section");
  const model::FrameIndex cam = model::frameIndex(robot, "camera");
  if (cam < 0) throw LiveScanError("localise", "board has no robot.frames.camera");
  const CameraIntrinsics k = intrinsicsFromBoard(*board.camera);
  LiveScanResult result;
  result.capture_source = camera.describe();
  model::Data data;

  // One frame at rest, its believed pose from the history at its time (nullopt: dropped).
  auto captureAtRest = [&](std::uint64_t seed) -> std::optional<RgbdFrame> {
    arm.dwell(o.pre_capture_dwell_s);
    std::optional<RgbdFrame> frame = camera.capture(seed);
    if (!frame) return std::nullopt;
    const auto q = arm.history().jointsAt(frame->timestamp_s);
    if (!q) return std::nullopt;
    model::forwardKinematics(robot, data, *q);
    frame->base_T_camera = toIsometry(model::framePose(robot, data, cam));
    return frame;
  };

  // 1. Localise.
  const double wall_start = wallNowS();
  const model::JointVector posture = board.gains.nullspace.posture;
  const IkResult survey = inPhase("localise", [&] {
    const StateSample first = arm.waitForFirstSample();
    result.link_start_s = first.control_s;
    const Eigen::Vector3d guess = o.work_cell.base_T_phantom.translation();
    const IkResult ik =
        solveIk(robot, data, cam, surveyCameraPose(guess, o.survey_height_m, o.survey_setback_m),
                posture, o.views.ik);
    if (!ik.converged) {
      std::ostringstream m;
      m << "survey pose unreachable (IK position error " << ik.position_error_m * 1e3 << " mm)";
      throw std::runtime_error(m.str());
    }
    return ik;
  });
  inPhase("localise", [&] {
    result.moves.push_back(arm.moveTo(survey.q));
    progress("localise", 40, "at the survey pose");
    std::optional<RgbdFrame> frame;
    for (int attempt = 0; attempt < o.survey_capture_attempts && !frame; ++attempt) {
      frame = captureAtRest(o.seed * 1000 + static_cast<std::uint64_t>(attempt) * 100000);
      if (!frame) ++result.frames_dropped;
    }
    if (!frame) throw std::runtime_error("no survey frame with a known pose");
    progress("localise", 60, "survey frame captured");
    const MarkerPlaneLocaliser localiser(k, markerOptionsFromBoard(*board.markers));
    result.plane = localiser.localise(*frame);
  });
  if (ground_truth != nullptr) {
    result.has_ground_truth = true;
    result.true_centre = ground_truth->markerCentre();
    result.true_normal = ground_truth->config().table_normal;
    result.centre_error_m = (result.plane.centre - result.true_centre).norm();
    result.normal_error_deg =
        std::acos(std::min(1.0, result.plane.normal.dot(result.true_normal))) * 180.0 / M_PI;
  }
  result.localise_end_s = arm.history().newest()->control_s;
  result.localise_wall_s = wallNowS() - wall_start;
  {
    std::ostringstream m;
    m.precision(4);
    m << "plane from " << result.plane.markers.size() << " markers, residual "
      << result.plane.rms_residual_m * 1e3 << " mm";
    progress("localise", 100, m.str());
  }

  // 2. Plan the orbit, clear of the table and of the ROI box.
  const double wall_reconstruct = wallNowS();
  inPhase("reconstruct", [&] {
    result.roi = fusionRoiFromMarkers(result.plane, board.markers->size_m, o.roi);
    ViewPlanOptions view_options = o.views;
    view_options.extra_ik_seeds.push_back(posture);
    result.plan = planOrbit(robot, "camera", result.plane.centre, result.plane.normal,
                            roiObstacles(result.plane, result.roi), survey.q, view_options);
    if (result.plan.waypoints.size() < 2) {
      throw std::runtime_error(
          "no orbit view reachable" +
          (result.plan.skipped.empty() ? std::string() : ": " + result.plan.skipped.front()));
    }
  });
  const size_t views = result.plan.waypoints.size() - 1;
  progress("reconstruct", 5,
           "orbit planned: " + std::to_string(views) + " of " +
               std::to_string(result.plan.views.size()) + " views reachable");

  // 3. Move, rest, capture, fuse.
  TsdfVolume volume(result.roi, o.tsdf);
  for (size_t i = 1; i <= views; ++i) {
    inPhase("reconstruct", [&] {
      result.moves.push_back(arm.moveTo(result.plan.waypoints[i]));
      std::optional<RgbdFrame> frame = captureAtRest(o.seed * 1000 + i);
      if (!frame) {
        ++result.frames_dropped;
        return;
      }
      volume.integrate(*frame, k);
      ++result.frames_fused;
    });
    progress("reconstruct", 5 + static_cast<int>(85 * i / views),
             viewText(i, views) + (result.frames_dropped > 0
                                       ? " (" + std::to_string(result.frames_dropped) + " dropped)"
                                       : std::string()));
  }
  if (result.frames_fused == 0) throw LiveScanError("reconstruct", "no frame with a known pose");
  result.reconstruct_end_s = arm.history().newest()->control_s;

  inPhase("reconstruct", [&] {
    FusedMesh fused =
        meshFromVolume(volume, result.plane, o.tsdf.voxel_m, o.table_band_m, o.triangle_budget);
    result.raw_triangles = fused.raw_triangles;
    result.cleaning = fused.cleaning;
    result.mesh = std::move(fused.mesh);
    result.mesh_rgb = std::move(fused.mesh_rgb);
    if (result.mesh.triangles.empty()) throw std::runtime_error("the fused mesh is empty");
  });
  if (ground_truth != nullptr) {
    result.error = errorAboveTable(result.mesh, ground_truth->config().phantom, result.true_centre,
                                   result.true_normal);
  }
  result.reconstruct_wall_s = wallNowS() - wall_reconstruct;
  progress("reconstruct", 100,
           "mesh: " + std::to_string(result.mesh.triangles.size()) + " triangles from " +
               std::to_string(result.frames_fused) + " frames");
  return result;
}

std::string LiveScanResult::report() const {
  std::ostringstream s;
  s.precision(4);
  s << "camera: " << capture_source << "\n";
  s << "plane: centre [" << plane.centre.transpose() << "] m, normal [" << plane.normal.transpose()
    << "], corner residual rms " << plane.rms_residual_m * 1e3 << " mm, markers";
  for (const auto& m : plane.markers) s << " " << m.id;
  s << "\n";
  if (has_ground_truth) {
    s << "plane vs ground truth: centre " << centre_error_m * 1e3 << " mm, normal "
      << normal_error_deg << " deg\n";
  }
  const int reached = static_cast<int>(plan.waypoints.size()) - 1;
  s << "views: " << reached << " reached, " << plan.views.size() - size_t(std::max(reached, 0))
    << " skipped; " << frames_fused << " frames fused, " << frames_dropped
    << " dropped (no robot-state samples within the gap)\n";
  for (const auto& why : plan.skipped) s << "  skipped: " << why << "\n";
  s << "moves:";
  for (const auto& m : moves) s << " " << m.duration_s;
  s << " s (commanded durations; survey first)\n";
  s << "time (controller clock: simulated on the sim board): localise "
    << localise_end_s - link_start_s << " s, reconstruct " << reconstruct_end_s - localise_end_s
    << " s; wall: localise " << localise_wall_s << " s, reconstruct " << reconstruct_wall_s
    << " s\n";
  s << "mesh: " << mesh.triangles.size() << " triangles, " << mesh.vertices.size()
    << " vertices (raw " << raw_triangles << "); " << cleaning.summary() << "\n";
  if (has_ground_truth) {
    s << "mesh vs ground truth: rms " << error.rms_m * 1e3 << " mm, p95 " << error.p95_m * 1e3
      << " mm, max " << error.max_m * 1e3 << " mm, coverage(2 mm) " << error.coverage * 100
      << " %\n";
  }
  return s.str();
}

}  // namespace ius::perception
