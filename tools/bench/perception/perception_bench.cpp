// Perception figures on the sim work cell: plane localisation over 20 seeds, and TSDF fusion of
// the same 60 rendered frames by our volume (free-space carving on) and by Open3D 0.16's
// UniformTSDFVolume, ScalableTSDFVolume and tensor VoxelBlockGrid on the CPU (same ROI, voxel,
// truncation and frames; bench/perception/open3d_tsdf_peers.hpp), every integrator at 1 and at 2
// threads, each mesh cleaned the same way and compared to ground truth;
// and the sparse volume on a room-scale scene (a 2.5 m room at 4 mm voxels).
#include <chrono>
#include <cmath>

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include <open3d/geometry/Image.h>

#include "bench/bench_registry.hpp"
#include "bench/perception/open3d_tsdf_peers.hpp"
#include "perception/core/camera_intrinsics.hpp"
#include "perception/fusion/fusion_roi.hpp"
#include "perception/fusion/marching_cubes.hpp"
#include "perception/fusion/mesh_cleaning.hpp"
#include "perception/fusion/mesh_error.hpp"
#include "perception/fusion/tsdf_volume.hpp"
#include "perception/localise/marker_plane.hpp"
#include "perception/scene/rgbd_renderer.hpp"
#include "perception/scene/sim_work_cell.hpp"

namespace {

using namespace ius::perception;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up_hint) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up_hint).normalized();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << x, z.cross(x), z;
  pose.translation() = eye;
  return pose;
}

// The frame's depth as Open3D takes it, with every pixel whose point lies outside the ROI
// (grown by nothing: the volumes are the ROI) blanked, and the extrinsic from the ROI's grid
// frame (Open3D's world) to the camera.
ius::bench::peers::Open3dDepthFrame depthInsideRoi(const RgbdFrame& frame,
                                                   const CameraIntrinsics& k, const TsdfRoi& roi) {
  auto depth = std::make_shared<open3d::geometry::Image>();
  depth->Prepare(frame.depth.cols, frame.depth.rows, 1, 2);
  const Eigen::Isometry3d grid_T_camera = roi.base_T_grid.inverse() * frame.base_T_camera;
  auto* out = reinterpret_cast<std::uint16_t*>(depth->data_.data());
  for (int v = 0; v < frame.depth.rows; ++v) {
    for (int u = 0; u < frame.depth.cols; ++u) {
      const std::uint16_t raw = frame.depth.at<std::uint16_t>(v, u);
      const Eigen::Vector3d in_grid = grid_T_camera * (k.ray(u, v) * raw * frame.depth_unit_m);
      const bool inside =
          (in_grid.array() >= 0.0).all() && (in_grid.array() <= roi.size_m.array()).all();
      out[v * frame.depth.cols + u] = inside ? raw : 0;
    }
  }
  return {depth, (frame.base_T_camera.inverse() * roi.base_T_grid).matrix()};
}

void addQuad(Mesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  const int base = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), {a, b, c, d});
  mesh.triangles.emplace_back(base, base + 1, base + 2);
  mesh.triangles.emplace_back(base, base + 2, base + 3);
}

void addBox(Mesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  auto p = [&](int x, int y, int z) {
    return Eigen::Vector3d(x ? hi.x() : lo.x(), y ? hi.y() : lo.y(), z ? hi.z() : lo.z());
  };
  addQuad(mesh, p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1));
  addQuad(mesh, p(0, 0, 0), p(0, 1, 0), p(1, 1, 0), p(1, 0, 0));
  addQuad(mesh, p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1));
  addQuad(mesh, p(0, 1, 0), p(0, 1, 1), p(1, 1, 1), p(1, 1, 0));
  addQuad(mesh, p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), p(0, 1, 0));
  addQuad(mesh, p(1, 0, 0), p(1, 1, 0), p(1, 1, 1), p(1, 0, 1));
}

}  // namespace

// A 2.4 m room (floor, four walls, ceiling) with a table, two cabinets and a dome phantom, seen
// by a camera turning on the spot at 1.3 m; fused into a 2.5 m cube at 4 mm voxels (16 mm
// truncation, 2 threads, no carving). Memory is the volume's (voxel data and brick index).
IUS_BENCH(tsdf_room) {
  SceneConfig config;
  config.table_point = Eigen::Vector3d(0, 0, 0.05);  // the floor
  Mesh& room = config.phantom;
  const double lo = 0.05, hi = 2.45;
  addBox(room, Eigen::Vector3d(lo, lo, lo), Eigen::Vector3d(hi, hi, hi));       // walls and ceiling
  addBox(room, Eigen::Vector3d(0.3, 0.3, lo), Eigen::Vector3d(1.1, 0.9, 0.8));  // table
  addBox(room, Eigen::Vector3d(1.9, 0.2, lo), Eigen::Vector3d(2.35, 0.7, 1.9));  // cabinet
  addBox(room, Eigen::Vector3d(0.2, 1.8, lo), Eigen::Vector3d(0.6, 2.35, 1.2));  // cabinet
  const int rings = 20, segments = 40;
  const Eigen::Vector3d dome(0.7, 0.6, 0.8);
  const int top = static_cast<int>(room.vertices.size());
  room.vertices.push_back(dome + Eigen::Vector3d(0, 0, 0.08));
  for (int r = 1; r <= rings; ++r) {
    const double theta = M_PI / 2 * r / rings;
    for (int sgm = 0; sgm < segments; ++sgm) {
      const double phi = 2 * M_PI * sgm / segments;
      room.vertices.push_back(dome + 0.08 * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                            std::sin(theta) * std::sin(phi),
                                                            std::cos(theta)));
    }
  }
  auto at = [&](int r, int sgm) { return top + 1 + (r - 1) * segments + (sgm % segments); };
  for (int sgm = 0; sgm < segments; ++sgm)
    room.triangles.emplace_back(top, at(1, sgm), at(1, sgm + 1));
  for (int r = 1; r < rings; ++r) {
    for (int sgm = 0; sgm < segments; ++sgm) {
      room.triangles.emplace_back(at(r, sgm), at(r + 1, sgm), at(r + 1, sgm + 1));
      room.triangles.emplace_back(at(r, sgm), at(r + 1, sgm + 1), at(r, sgm + 1));
    }
  }
  const SimScene scene(config);
  const CameraIntrinsics k = intrinsicsFromBoard(*context.board.camera);
  DepthNoiseModel noise = noiseFromBoard(*context.board.camera);
  noise.max_range_m = 4.0;
  const RgbdRenderer renderer(scene, k, noise);
  const int kFrames = 24;
  std::vector<RgbdFrame> frames;
  const Eigen::Vector3d eye(1.25, 1.25, 1.3);
  for (int i = 0; i < kFrames; ++i) {
    const double yaw = 2.0 * M_PI * i / kFrames;
    const Eigen::Vector3d target = eye + Eigen::Vector3d(std::cos(yaw), std::sin(yaw), -0.45);
    const Eigen::Isometry3d pose = lookAt(eye, target, Eigen::Vector3d::UnitZ());
    const RenderedFrame r = renderer.render(pose, 9000 + i);
    frames.push_back({r.color, r.depth, context.board.camera->depth_unit_m, i / 30.0, pose});
  }
  TsdfRoi roi;
  roi.size_m = Eigen::Vector3d::Constant(2.5);
  TsdfOptions options;
  options.voxel_m = 0.004;
  options.truncation_m = 0.016;
  TsdfVolume volume(roi, options);
  const auto start = Clock::now();
  for (const auto& f : frames) volume.integrate(f, k);
  const double ms = msSince(start) / kFrames;
  const auto extract_start = Clock::now();
  const Mesh mesh = extractSurface(volume);
  ius::bench::report("tsdf_room_ms_per_frame", ms, "ms");
  ius::bench::report("tsdf_room_mb", double(volume.memoryBytes()) / 1e6, "MB");
  ius::bench::report("tsdf_room_bricks", double(volume.brickCount()), "count");
  ius::bench::report("tsdf_room_extract_ms", msSince(extract_start), "ms");
  ius::bench::report("tsdf_room_mesh_triangles", double(mesh.triangles.size()), "count");
}

IUS_BENCH(perception_localise_and_fuse) {
  const auto& board = context.board;
  const CameraIntrinsics k = intrinsicsFromBoard(*board.camera);
  const SimScene scene(simWorkCell(board));
  const RgbdRenderer renderer(scene, k, noiseFromBoard(*board.camera));
  const Eigen::Vector3d centre_true = scene.markerCentre();
  const Eigen::Vector3d normal_true = scene.config().table_normal;

  // 1. Localisation from a view above the phantom, 20 seeds (pose jitter and noise).
  const MarkerPlaneLocaliser localiser(k, markerOptionsFromBoard(*board.markers));
  double worst_centre = 0.0, worst_normal = 0.0;
  PlaneEstimate plane;
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.04, 0.04);
    const Eigen::Vector3d eye =
        centre_true + Eigen::Vector3d(-0.12 + u(rng), u(rng), 0.42 + u(rng));
    const Eigen::Isometry3d pose = lookAt(eye, centre_true, Eigen::Vector3d::UnitY());
    const RenderedFrame r = renderer.render(pose, 1000 + seed);
    RgbdFrame f{r.color, r.depth, board.camera->depth_unit_m, 0.0, pose};
    const PlaneEstimate est = localiser.localise(f);
    worst_centre = std::max(worst_centre, (est.centre - centre_true).norm());
    worst_normal = std::max(worst_normal, std::acos(std::min(1.0, est.normal.dot(normal_true))));
    if (seed == 0) plane = est;
  }
  ius::bench::report("plane_centre_error_mm", worst_centre * 1e3, "mm");
  ius::bench::report("plane_normal_error_deg", worst_normal * 180.0 / M_PI, "deg");

  // 2. 60 frames orbiting the normal at 45 deg and 0.30 m, rendered once.
  const int kFrames = 60;
  std::vector<RgbdFrame> frames;
  const auto render_start = Clock::now();
  const Eigen::Vector3d e1 = plane.normal.unitOrthogonal(), e2 = plane.normal.cross(e1);
  for (int i = 0; i < kFrames; ++i) {
    const double phi = 2.0 * M_PI * i / kFrames;
    const Eigen::Vector3d dir = std::cos(M_PI / 4) * plane.normal +
                                std::sin(M_PI / 4) * (std::cos(phi) * e1 + std::sin(phi) * e2);
    const Eigen::Isometry3d pose = lookAt(plane.centre + 0.30 * dir, plane.centre, plane.normal);
    const RenderedFrame r = renderer.render(pose, 5000 + i);
    frames.push_back({r.color, r.depth, board.camera->depth_unit_m, i / 30.0, pose});
  }
  ius::bench::report("sim_render_ms_per_frame", msSince(render_start) / kFrames, "ms");

  // ROI: the marker quad shrunk to the markers' inner edges, made a cube for Open3D's volume.
  std::vector<Eigen::Vector3d> corners;
  for (const auto& m : plane.markers)
    corners.insert(corners.end(), m.corners.begin(), m.corners.end());
  RoiBounds bounds;
  bounds.margin_m = -board.markers->size_m;
  TsdfRoi roi = roiFromMarkerQuad(corners, plane.centre, plane.normal, bounds);
  const double length = roi.size_m.head<2>().maxCoeff();
  roi.size_m = Eigen::Vector3d::Constant(length);
  TsdfOptions options;
  const int resolution = static_cast<int>(std::ceil(length / options.voxel_m));
  roi.size_m = Eigen::Vector3d::Constant(resolution * options.voxel_m);

  CleaningOptions cleaning;
  cleaning.plane_point = plane.centre;
  cleaning.plane_normal = plane.normal;
  const auto region = [&](const Eigen::Vector3d& p) {
    return (p - centre_true).dot(normal_true) > 0.003;
  };
  const auto errorOf = [&](Mesh mesh) {
    return meshError(cleanPhantomMesh(mesh, cleaning), scene.config().phantom, region);
  };

  // Ours, with free-space carving on (as Open3D's integrators carve inside their blocks), at 1
  // and 2 threads.
  double ours_ms[2] = {0.0, 0.0};
  Mesh ours_mesh;
  for (int threads = 1; threads <= 2; ++threads) {
    TsdfOptions run = options;
    run.threads = threads;
    run.carve_free_space = true;
    TsdfVolume ours(roi, run);
    const auto ours_start = Clock::now();
    for (const auto& f : frames) ours.integrate(f, k);
    ours_ms[threads - 1] = msSince(ours_start) / kFrames;
    if (threads == 2) ours_mesh = extractSurface(ours);
  }
  const MeshErrorReport ours_error = errorOf(ours_mesh);

  // Open3D: the same frames with the depth outside the ROI blanked (Open3D takes no ROI), the
  // same voxel, truncation and depth range, each integrator at 1 and 2 threads.
  ius::bench::peers::Open3dTsdfSetup setup;
  setup.width = k.width;
  setup.height = k.height;
  setup.fx = k.fx;
  setup.fy = k.fy;
  setup.cx = k.cx;
  setup.cy = k.cy;
  setup.depth_scale = 1.0 / board.camera->depth_unit_m;
  setup.voxel_m = options.voxel_m;
  setup.truncation_m = options.truncation_m;
  setup.uniform_length_m = roi.size_m.x();
  std::vector<ius::bench::peers::Open3dDepthFrame> o3d_frames;
  for (const auto& f : frames) o3d_frames.push_back(depthInsideRoi(f, k, roi));
  using ius::bench::peers::Open3dIntegrator;
  double best_o3d_ms[2] = {1e300, 1e300};
  for (const Open3dIntegrator integrator : {Open3dIntegrator::kUniform, Open3dIntegrator::kScalable,
                                            Open3dIntegrator::kVoxelBlockGrid}) {
    const std::string name = std::string("open3d_") + integratorName(integrator);
    for (int threads = 1; threads <= 2; ++threads) {
      const auto result = ius::bench::peers::runOpen3dTsdf(integrator, setup, o3d_frames, threads);
      ius::bench::report(name + "_tsdf_ms_per_frame_" + std::to_string(threads) + "t",
                         result.ms_per_frame, "ms");
      best_o3d_ms[threads - 1] = std::min(best_o3d_ms[threads - 1], result.ms_per_frame);
      if (threads == 2) {
        Mesh o3d_mesh;
        for (const auto& v : result.vertices) o3d_mesh.vertices.push_back(roi.base_T_grid * v);
        for (const auto& t : result.triangles) o3d_mesh.triangles.push_back(t);
        const MeshErrorReport o3d_error = errorOf(o3d_mesh);
        ius::bench::report(name + "_mesh_rms_error_mm", o3d_error.rms_m * 1e3, "mm");
        ius::bench::report(name + "_mesh_gt_coverage_2mm", o3d_error.coverage * 100.0, "%");
      }
    }
  }

  ius::bench::report("tsdf_integrate_ms_per_frame", ours_ms[1], "ms");
  ius::bench::report("tsdf_integrate_ms_per_frame_1t", ours_ms[0], "ms");
  ius::bench::report("tsdf_integrate_ms_per_frame_2t", ours_ms[1], "ms");
  ius::bench::report("tsdf_vs_best_open3d_speedup_1t", best_o3d_ms[0] / ours_ms[0], "x");
  ius::bench::report("tsdf_vs_best_open3d_speedup_2t", best_o3d_ms[1] / ours_ms[1], "x");
  ius::bench::report("mesh_rms_error_mm", ours_error.rms_m * 1e3, "mm");
  ius::bench::report("mesh_p95_error_mm", ours_error.p95_m * 1e3, "mm");
  ius::bench::report("mesh_gt_coverage_2mm", ours_error.coverage * 100.0, "%");
  ius::bench::report("mesh_triangles", double(ours_mesh.triangles.size()), "count");
}
