// The sparse TSDF (bricks on demand, no per-axis limit), marching cubes and cleaning against the
// control side's gate on any scene, free-space carving, the depth cut-off and fused colour
// (issue 14, items 9, 10, 11 and 13).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include "geometry/mesh_plausibility.hpp"
#include "geometry/ply_io.hpp"
#include "geometry/triangle_mesh.hpp"
#include "perception/core/pose.hpp"
#include "perception/fusion/coloured_mesh.hpp"
#include "perception/fusion/fusion_roi.hpp"
#include "perception/fusion/marching_cubes.hpp"
#include "perception/fusion/mesh_cleaning.hpp"
#include "perception/fusion/tsdf_volume.hpp"
#include "perception/scene/rgbd_renderer.hpp"
#include "scene_fixture.hpp"

using namespace ius;
using namespace ius::perception;
using namespace ius::perception::testing;

namespace {

CameraIntrinsics smallCamera() {
  CameraIntrinsics k;
  k.width = 160;
  k.height = 120;
  k.fx = k.fy = 110;
  k.cx = 80.3;
  k.cy = 59.6;
  return k;
}

// Depth (mm) of the camera-frame plane n . p = c at every pixel.
cv::Mat planeDepth(const CameraIntrinsics& k, const Eigen::Vector3d& n, double c) {
  cv::Mat depth(k.height, k.width, CV_16U, cv::Scalar(0));
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double z = c / n.dot(k.ray(u, v));
      if (z > 0) depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(z * 1e3));
    }
  }
  return depth;
}

// The gate ius-control applies: the mesh channel's validateMesh, then the plausibility check.
void requirePassesGate(const Mesh& mesh, const geometry::PlausibilityLimits& limits,
                       bool full_plausibility) {
  const auto invalid = geometry::validateMesh(mesh);
  INFO((invalid ? *invalid : std::string("valid")));
  REQUIRE_FALSE(invalid);
  geometry::MeshPlausibilityFigures figures;
  const auto implausible = geometry::checkPlausibility(mesh, limits, &figures);
  INFO("non-manifold " << figures.non_manifold_edges << " inconsistent "
                       << figures.inconsistent_edges << " pieces " << figures.significant_components
                       << ": " << (implausible ? *implausible : std::string("plausible")));
  REQUIRE(figures.non_manifold_edges == 0);
  REQUIRE(figures.inconsistent_edges == 0);
  if (full_plausibility) REQUIRE_FALSE(implausible);
}

// The real cortex cap (data/cortex, from ../shared/data), its top 4 cm above a table, under the
// scene's markers.
Mesh cortexOnTable() {
  geometry::TriangleMesh cap;
  const auto error =
      geometry::readPly(std::string(IUS_SOURCE_DIR) + "/data/cortex/cortex_cap.ply", cap);
  INFO((error ? *error : ""));
  REQUIRE_FALSE(error);
  Eigen::Vector3d top = cap.vertices[0];
  for (const auto& v : cap.vertices)
    if (v.z() > top.z()) top = v;
  for (auto& v : cap.vertices) v += kPhantomCentre + Eigen::Vector3d(0, 0, 0.04) - top;
  return cap;
}

std::vector<RgbdFrame> orbitFrames(const RgbdRenderer& renderer, int views, double tilt_deg,
                                   std::uint64_t seed) {
  std::vector<RgbdFrame> frames;
  for (int i = 0; i < views; ++i) {
    const double phi = 2 * M_PI * i / views, tilt = tilt_deg * M_PI / 180;
    const Eigen::Vector3d eye =
        kPhantomCentre + 0.32 * Eigen::Vector3d(std::sin(tilt) * std::cos(phi),
                                                std::sin(tilt) * std::sin(phi), std::cos(tilt));
    const Eigen::Isometry3d pose = lookAt(eye, kPhantomCentre);
    const RenderedFrame r = renderer.render(pose, seed + i);
    RgbdFrame f;
    f.color = r.color;
    f.depth = r.depth;
    f.base_T_camera = pose;
    frames.push_back(f);
  }
  return frames;
}

}  // namespace

TEST_CASE("Sparse TSDF equals the brute-force projective TSDF voxel by voxel") {
  CameraIntrinsics k = smallCamera();
  k.distortion = {-0.1, 0.02, 0.001, -0.001, 0.0};
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, -1.0).normalized();  // toward the camera
  RgbdFrame f;
  f.depth = planeDepth(k, n, n.dot(Eigen::Vector3d(0, 0, 0.25)));
  f.base_T_camera =
      perturbation(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.01, 0.02, -0.03));
  TsdfRoi roi;
  roi.base_T_grid = f.base_T_camera * Eigen::Translation3d(-0.03, -0.03, 0.22) *
                    Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  roi.size_m = Eigen::Vector3d(0.061, 0.063, 0.059);
  for (bool carve : {false, true}) {
    TsdfOptions o;
    o.carve_free_space = carve;
    TsdfVolume vol(roi, o);
    vol.integrate(f, k);
    const Eigen::Isometry3d cam_T_base = f.base_T_camera.inverse();
    int checked = 0, in_band = 0;
    for (int kk = 0; kk < vol.nz(); ++kk) {
      for (int j = 0; j < vol.ny(); ++j) {
        for (int i = 0; i < vol.nx(); ++i) {
          const Eigen::Vector3d p = cam_T_base * vol.voxelCentre(i, j, kk);
          const Eigen::Vector2d px = k.project(p);
          // Skip voxels whose pixel is a rounding tie between float and double arithmetic.
          const double fu = px.x() - std::floor(px.x()), fv = px.y() - std::floor(px.y());
          if (std::abs(fu - 0.5) < 1e-3 || std::abs(fv - 0.5) < 1e-3) continue;
          const int u = int(std::floor(px.x() + 0.5)), v = int(std::floor(px.y() + 0.5));
          double sdf = 1e9;
          if (u >= 0 && v >= 0 && u < k.width && v < k.height && f.depth.at<std::uint16_t>(v, u))
            sdf = f.depth.at<std::uint16_t>(v, u) * 1e-3 - p.z();
          ++checked;
          if (std::abs(sdf) <= o.truncation_m - 1e-5) {
            ++in_band;
            // Every voxel in the band was allocated and updated once, with sdf / truncation.
            REQUIRE(vol.weight(i, j, kk) == 1.0f);
            REQUIRE(vol.tsdf(i, j, kk) == Approx(sdf / o.truncation_m).margin(1e-4));
          } else if (sdf < -o.truncation_m - 1e-5 || sdf > 1e8) {
            REQUIRE(vol.weight(i, j, kk) == 0.0f);  // behind the band, or not seen
          } else if (sdf > o.truncation_m + 1e-5) {
            // In front of the band: free space, updated only with carving (allocated bricks).
            if (!carve) REQUIRE(vol.weight(i, j, kk) == 0.0f);
            if (carve && vol.weight(i, j, kk) > 0) REQUIRE(vol.tsdf(i, j, kk) == 1.0f);
          }
        }
      }
    }
    REQUIRE(in_band > 20000);
    REQUIRE(checked > 200000);
    // Sparse: far fewer bricks than the ROI holds.
    const size_t all_bricks =
        size_t((vol.nx() + 7) / 8) * ((vol.ny() + 7) / 8) * ((vol.nz() + 7) / 8);
    REQUIRE(vol.brickCount() < all_bricks / 2);
  }
}

TEST_CASE("Sparse TSDF: a 2.5 m room at 4 mm is accepted and costs memory for its surface only") {
  CameraIntrinsics k;  // 640 x 480, the board's D435 depth intrinsics
  RgbdFrame f;
  f.depth = planeDepth(k, Eigen::Vector3d(0, 0, -1), -2.0);  // a wall 2 m ahead
  f.base_T_camera.translation() = Eigen::Vector3d(1.25, 1.25, 0.2);
  TsdfRoi roi;
  roi.size_m = Eigen::Vector3d::Constant(2.5);
  TsdfOptions o;
  o.voxel_m = 0.004;
  o.truncation_m = 0.016;
  TsdfVolume vol(roi, o);
  REQUIRE(vol.nx() == 625);  // over the old 512 per-axis limit
  vol.integrate(f, k);
  const double mb = double(vol.memoryBytes()) / 1e6;
  INFO("bricks " << vol.brickCount() << ", " << mb << " MB");
  // The wall seen (about 3.3 x 2.5 m, cut to the ROI) needs ~2 brick layers of 32 mm bricks.
  REQUIRE(vol.brickCount() > 5000);
  REQUIRE(mb < 100.0);  // dense: 625^3 x 8 B = 1953 MB
  const Mesh mesh = extractSurface(vol);
  REQUIRE(mesh.triangles.size() > 100000);
  for (const auto& v : mesh.vertices) REQUIRE(v.z() == Approx(2.2).margin(0.0005));
  REQUIRE_FALSE(geometry::validateMesh(mesh));
  // A long axis costs nothing until it is observed.
  roi.size_m = Eigen::Vector3d(40.0, 2.5, 2.5);
  REQUIRE_NOTHROW(TsdfVolume(roi, o));
  REQUIRE_THROWS_WITH(
      TsdfVolume(TsdfRoi{Eigen::Isometry3d::Identity(), Eigen::Vector3d(5000, 1, 1)}, o),
      Catch::Contains("fusion ROI axis 0"));
}

TEST_CASE("Real cortex fused at 4 5 and 6 mm: marching cubes and cleaning pass the control gate") {
  SceneConfig config = testSceneConfig();
  config.phantom = cortexOnTable();
  const SimScene scene(config);
  const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
  const std::vector<RgbdFrame> frames = orbitFrames(renderer, 6, 40, 300);
  std::vector<Eigen::Vector3d> corners;
  for (int m = 0; m < 4; ++m)
    for (const auto& c : scene.markerCorners(m)) corners.push_back(c);
  RoiBounds bounds;
  bounds.height_m = 0.06;
  const TsdfRoi roi = roiFromMarkerQuad(corners, kPhantomCentre, Eigen::Vector3d::UnitZ(), bounds);
  geometry::PlausibilityLimits limits;
  limits.expected_centre = kPhantomCentre;
  for (double voxel : {0.004, 0.005, 0.006}) {
    INFO("voxel " << voxel * 1e3 << " mm");
    TsdfOptions o;
    o.voxel_m = voxel;
    o.truncation_m = 4 * voxel;
    o.carve_free_space = true;
    TsdfVolume vol(roi, o);
    for (const auto& f : frames) vol.integrate(f, renderer.intrinsics());
    const Mesh raw = extractSurface(vol);
    REQUIRE(raw.triangles.size() > 500);
    // Raw output: table and cortex in one sheet, no sliver, no topology the gate refuses.
    REQUIRE_FALSE(geometry::validateMesh(raw));
    requirePassesGate(raw, limits, false);
    CleaningOptions cleaning;
    cleaning.plane_point = kPhantomCentre;
    cleaning.min_triangle_area_m2 = minTriangleArea(voxel);
    for (int budget : {100000, 1500, 400}) {
      INFO("budget " << budget);
      CleaningReport report;
      cleaning.triangle_budget = budget;
      const Mesh mesh = cleanPhantomMesh(raw, cleaning, &report);
      INFO(report.summary());
      REQUIRE(int(mesh.triangles.size()) <= budget);
      requirePassesGate(mesh, limits, true);
      // Without the table cut (a scene that is not a phantom on a table).
      cleaning.drop_table = false;
      requirePassesGate(cleanPhantomMesh(raw, cleaning), limits, false);
      cleaning.drop_table = true;
    }
  }
}

TEST_CASE("Cleaning repairs what clustering breaks: folds and edges in three triangles") {
  // Two squares sharing an edge plus a fin on that edge (edge 1-2 in three triangles), a fold (a
  // triangle and its reverse, which also puts edge 4-5 in three) and a sliver: the gate refuses
  // each; after repairForGate none is left.
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0},   {1, 1, 0}, {0, 1, 0},    {2, 0, 0},
                {2, 1, 0}, {1, 0.5, 1}, {3, 0, 0}, {3, 1e-9, 0}, {3.5, 0, 0}};
  for (auto& v : m.vertices) v *= 0.01;
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2},
                 {1, 2, 6}, {4, 7, 5}, {4, 5, 7}, {7, 9, 8}};
  geometry::MeshPlausibilityFigures before =
      geometry::measurePlausibility(m, Eigen::Vector3d::UnitZ());
  REQUIRE(before.non_manifold_edges == 2);
  const int removed = repairForGate(m, 1e-13);
  REQUIRE(removed == 6);  // the 3 on edge 1-2, the fold pair, the sliver
  REQUIRE(m.triangles.size() == 2);
  const Mesh kept = compact(m);
  const auto after = geometry::measurePlausibility(kept, Eigen::Vector3d::UnitZ());
  REQUIRE(after.non_manifold_edges == 0);
  REQUIRE(after.inconsistent_edges == 0);
  REQUIRE_FALSE(geometry::validateMesh(kept));
}

TEST_CASE(
    "Free-space carving removes a surface that grazing views at 80 to 89 deg placed wrongly") {
  // Grazing views see the table 12 mm too high (stereo at grazing incidence); head-on views see
  // it right. Without carving the head-on views never touch voxels more than the truncation in
  // front of the true table, so the grazing views' false sheet stays; with carving they clear it.
  const Mesh far_away = sphericalCap(Eigen::Vector3d(5, 5, -1), 0.01, 0.005, 4, 8);
  SceneConfig truth_config;
  truth_config.phantom = far_away;
  SceneConfig ghost_config = truth_config;
  ghost_config.table_point = Eigen::Vector3d(0, 0, 0.012);
  const SimScene truth(truth_config), ghost(ghost_config);
  DepthNoiseModel exact;
  exact.enabled = false;  // no noise, no grazing drop-out: the wrong depth is all there is
  const CameraIntrinsics k = smallCamera();
  const RgbdRenderer true_view(truth, k, exact), grazing_view(ghost, k, exact);
  const Eigen::Vector3d target(0.5, 0, 0.012);
  std::vector<RgbdFrame> frames;
  const double incidences[4] = {80, 83, 86, 89};
  for (int i = 0; i < 4; ++i) {
    const double phi = M_PI / 2 * i, theta = incidences[i] * M_PI / 180;
    const double along = 0.3;
    const Eigen::Vector3d eye =
        target +
        Eigen::Vector3d(along * std::cos(phi), along * std::sin(phi), along / std::tan(theta));
    RgbdFrame f;
    f.base_T_camera = lookAt(eye, target);
    f.depth = grazing_view.render(f.base_T_camera, i).depth;
    frames.push_back(f);
  }
  for (int i = 0; i < 8; ++i) {
    const double phi = M_PI / 4 * i;
    RgbdFrame f;
    f.base_T_camera = lookAt(Eigen::Vector3d(0.5, 0, 0) +
                                 Eigen::Vector3d(0.05 * std::cos(phi), 0.05 * std::sin(phi), 0.3),
                             Eigen::Vector3d(0.5, 0, 0));
    f.depth = true_view.render(f.base_T_camera, 10 + i).depth;
    frames.push_back(f);
  }
  TsdfRoi roi;
  roi.base_T_grid.translation() = Eigen::Vector3d(0.45, -0.05, -0.01);
  roi.size_m = Eigen::Vector3d(0.1, 0.1, 0.04);
  auto ghostAndTable = [&](bool carve) {
    TsdfOptions o;
    o.voxel_m = 0.001;
    o.truncation_m = 0.008;
    o.carve_free_space = carve;
    TsdfVolume vol(roi, o);
    for (const auto& f : frames) vol.integrate(f, k);
    const Mesh mesh = extractSurface(vol);
    int ghost_vertices = 0, table_vertices = 0;
    for (const auto& v : mesh.vertices) {
      ghost_vertices += v.z() > 0.006;
      table_vertices += std::abs(v.z()) < 0.001;
    }
    return std::make_pair(ghost_vertices, table_vertices);
  };
  const auto [ghost_off, table_off] = ghostAndTable(false);
  const auto [ghost_on, table_on] = ghostAndTable(true);
  INFO("without carving: " << ghost_off << " false-sheet vertices, " << table_off
                           << " table; with: " << ghost_on << ", " << table_on);
  REQUIRE(ghost_off > 1000);
  REQUIRE(ghost_on < ghost_off / 100);
  REQUIRE(table_on > 1000);
  REQUIRE(table_on >= table_off / 2);
}

TEST_CASE("Depth cut-off drops far depth and colour is fused into a coloured PLY") {
  const CameraIntrinsics k = smallCamera();
  RgbdFrame f;
  f.depth = cv::Mat(k.height, k.width, CV_16U, cv::Scalar(300));                     // 0.3 m
  f.depth(cv::Rect(k.width / 2, 0, k.width / 2, k.height)).setTo(cv::Scalar(1200));  // 1.2 m
  f.color = cv::Mat(k.height, k.width, CV_8UC3, cv::Scalar(0, 0, 255));              // BGR: red
  f.color(cv::Rect(0, 0, k.width / 4, k.height)).setTo(cv::Scalar(255, 0, 0));       // blue quarter
  TsdfRoi roi;
  roi.base_T_grid.translation() = Eigen::Vector3d(-1.0, -1.0, 0.1);
  roi.size_m = Eigen::Vector3d(2.0, 2.0, 1.5);
  TsdfOptions o;
  o.voxel_m = 0.004;
  o.truncation_m = 0.016;
  o.max_depth_m = 0.8;
  o.integrate_color = true;
  TsdfVolume vol(roi, o);
  vol.integrate(f, k);
  for (size_t b = 0; b < vol.brickCount(); ++b) {
    const Eigen::Vector3i c = vol.brickCoord(b) * TsdfVolume::kBrick;
    REQUIRE(vol.voxelCentre(c.x(), c.y(), c.z()).z() < 0.8);
  }
  const Mesh mesh = extractSurface(vol);
  REQUIRE(mesh.triangles.size() > 1000);
  for (const auto& v : mesh.vertices) REQUIRE(v.z() == Approx(0.3).margin(0.0005));
  const VertexColours rgb = sampleVertexColours(vol, mesh);
  REQUIRE(rgb.size() == mesh.vertices.size());
  int blue = 0, red = 0;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const double u = k.project(mesh.vertices[i]).x();
    if (u < k.width / 4 - 3) {
      REQUIRE(rgb[i] == std::array<std::uint8_t, 3>{0, 0, 255});
      ++blue;
    } else if (u > k.width / 4 + 3 && u < k.width / 2 - 3) {
      REQUIRE(rgb[i] == std::array<std::uint8_t, 3>{255, 0, 0});
      ++red;
    }
  }
  REQUIRE(blue > 100);
  REQUIRE(red > 100);

  // Grey (IR) and BGRA colour fuse as well.
  for (int type : {CV_8UC1, CV_8UC4}) {
    RgbdFrame g = f;
    cv::cvtColor(f.color, g.color, type == CV_8UC1 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGR2BGRA);
    TsdfVolume v2(roi, o);
    v2.integrate(g, k);
    const VertexColours c2 = sampleVertexColours(v2, mesh);
    const std::uint8_t grey_red = static_cast<std::uint8_t>(std::lround(0.299 * 255));
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      const double u = k.project(mesh.vertices[i]).x();
      if (u > k.width / 4 + 3 && u < k.width / 2 - 3) {
        const std::array<std::uint8_t, 3> expected =
            type == CV_8UC1 ? std::array<std::uint8_t, 3>{grey_red, grey_red, grey_red}
                            : std::array<std::uint8_t, 3>{255, 0, 0};
        REQUIRE(c2[i] == expected);
      }
    }
  }
  RgbdFrame bad = f;
  f.color.convertTo(bad.color, CV_32FC3);
  REQUIRE_THROWS_WITH(vol.integrate(bad, k), Catch::Contains("is not CV_8UC1, CV_8UC3 or CV_8UC4"));

  // The coloured PLY, binary and ASCII: geometry's reader (which skips colour) reads the same
  // mesh back; the ASCII colours are read here.
  const auto dir =
      std::filesystem::temp_directory_path() / ("ius_colour_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (bool binary : {true, false}) {
    const std::string path = (dir / (binary ? "bin.ply" : "ascii.ply")).string();
    REQUIRE_FALSE(writeColouredPly(mesh, rgb, path, binary));
    geometry::TriangleMesh back;
    const auto error = geometry::readPly(path, back);
    INFO((error ? *error : ""));
    REQUIRE_FALSE(error);
    REQUIRE(back.vertices.size() == mesh.vertices.size());
    REQUIRE(back.triangles == mesh.triangles);
    for (size_t i = 0; i < mesh.vertices.size(); ++i) REQUIRE(back.vertices[i] == mesh.vertices[i]);
    if (!binary) {
      std::ifstream in(path);
      std::string line;
      while (std::getline(in, line) && line != "end_header") {
      }
      for (size_t i = 0; i < mesh.vertices.size(); ++i) {
        std::getline(in, line);
        std::istringstream s(line);
        double x, y, z;
        int r, g, b;
        s >> x >> y >> z >> r >> g >> b;
        REQUIRE(std::array<int, 3>{r, g, b} == std::array<int, 3>{rgb[i][0], rgb[i][1], rgb[i][2]});
      }
    }
  }
  std::filesystem::remove_all(dir);
  REQUIRE(writeColouredPly(mesh, VertexColours(3), (dir / "x.ply").string()).has_value());
}
