#include <catch2/catch.hpp>

#include <filesystem>

#include "perception/fusion/fusion_roi.hpp"
#include "perception/fusion/marching_cubes.hpp"
#include "perception/fusion/mesh_cleaning.hpp"
#include "perception/fusion/mesh_error.hpp"
#include "perception/fusion/tsdf_volume.hpp"
#include "perception/scene/rgbd_renderer.hpp"
#include "scene_fixture.hpp"

using namespace ius::perception;
using namespace ius::perception::testing;

TEST_CASE("TSDF of a plane seen head-on: zero crossing at the plane depth") {
  CameraIntrinsics k;
  k.width = 160;
  k.height = 120;
  k.fx = k.fy = 100;
  k.cx = 80;
  k.cy = 60;
  RgbdFrame f;
  f.depth = cv::Mat(k.height, k.width, CV_16U, cv::Scalar(300));  // 0.300 m
  TsdfRoi roi;
  roi.base_T_grid.translation() = Eigen::Vector3d(-0.02, -0.02, 0.28);
  roi.size_m = Eigen::Vector3d(0.04, 0.04, 0.04);
  TsdfVolume vol(roi, TsdfOptions{});
  vol.integrate(f, k);
  const Mesh m = extractSurface(vol);
  REQUIRE(m.triangles.size() > 1000);
  for (const auto& v : m.vertices) REQUIRE(v.z() == Approx(0.300).margin(1e-6));
  // Normals face the camera (free space toward -z).
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d n =
        (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    REQUIRE(n.z() < 0);
  }
  // A crack-free sheet: boundary edges only on the outer rim of the observed square.
  REQUIRE(boundaryEdgeCount(m) < 4 * 45 * 2);
  REQUIRE_THROWS_WITH(TsdfVolume(roi, TsdfOptions{0.0, 0.004, 1, 10}), Catch::Contains("voxel_m"));
}

TEST_CASE("Cleaning: table dropped, largest component kept, small holes filled, budget held") {
  Mesh cap = sphericalCap(kPhantomCentre, kCapRadius, kCapHeight, 40, 80);
  const int cap_tris = int(cap.triangles.size());
  // Punch a small hole (the two triangles of one quad in ring 10: a 4-edge loop), then add a
  // stray triangle and a table patch.
  Mesh m;
  m.vertices = cap.vertices;
  const int quad = 80 + ((10 - 1) * 80 + 5) * 2;
  for (int i = 0; i < cap_tris; ++i)
    if (i != quad && i != quad + 1) m.triangles.push_back(cap.triangles[i]);
  const int base = int(m.vertices.size());
  m.vertices.push_back(Eigen::Vector3d(0.7, 0, 0.03));
  m.vertices.push_back(Eigen::Vector3d(0.701, 0, 0.03));
  m.vertices.push_back(Eigen::Vector3d(0.7, 0.001, 0.03));
  m.triangles.emplace_back(base, base + 1, base + 2);
  m.vertices.push_back(Eigen::Vector3d(0.3, -0.1, 0.0005));
  m.vertices.push_back(Eigen::Vector3d(0.32, -0.1, 0.0005));
  m.vertices.push_back(Eigen::Vector3d(0.3, -0.08, 0.0005));
  m.triangles.emplace_back(base + 3, base + 4, base + 5);
  CleaningOptions o;
  o.plane_point = Eigen::Vector3d::Zero();
  o.triangle_budget = 1000000;
  CleaningReport r;
  const Mesh cleaned = cleanPhantomMesh(m, o, &r);
  REQUIRE(r.table_triangles >= 1);
  REQUIRE(r.dropped_component_triangles == 1);
  REQUIRE(r.holes_filled == 1);
  REQUIRE(int(cleaned.triangles.size()) == (cap_tris - 2) - (r.table_triangles - 1) + 4);
  REQUIRE(boundaryEdgeCount(cleaned) == boundaryEdgeCount(cleanPhantomMesh(cap, o)));
  o.triangle_budget = 2000;
  const Mesh small = cleanPhantomMesh(m, o, &r);
  REQUIRE(small.triangles.size() <= 2000);
  REQUIRE(small.triangles.size() > 1000);
  for (const auto& v : small.vertices) {
    REQUIRE(sphereDistance(kPhantomCentre, kCapRadius, kCapHeight, v) < 0.002);
  }
}

TEST_CASE("Fusion of noisy rendered frames reconstructs the cap within the accuracy bounds") {
  const SimScene scene(testSceneConfig(60, 120));
  const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
  std::vector<Eigen::Vector3d> corners;
  for (int m = 0; m < 4; ++m)
    for (const auto& c : scene.markerCorners(m)) corners.push_back(c);
  RoiBounds bounds;
  bounds.height_m = 0.05;
  const TsdfRoi roi =
      roiFromMarkerQuad(corners, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), bounds);
  TsdfVolume vol(roi, TsdfOptions{});
  const int frames = 12;
  for (int i = 0; i < frames; ++i) {
    const double phi = 2 * M_PI * i / frames;
    const Eigen::Vector3d eye =
        kPhantomCentre + 0.30 * Eigen::Vector3d(std::sin(M_PI / 4) * std::cos(phi),
                                                std::sin(M_PI / 4) * std::sin(phi),
                                                std::cos(M_PI / 4));
    const Eigen::Isometry3d pose = lookAt(eye, kPhantomCentre);
    const RenderedFrame r = renderer.render(pose, 100 + i);
    RgbdFrame f;
    f.depth = r.depth;
    f.base_T_camera = pose;
    vol.integrate(f, renderer.intrinsics());
  }
  const Mesh raw = extractSurface(vol);
  CleaningOptions o;
  o.triangle_budget = 100000;
  CleaningReport cr;
  const Mesh mesh = cleanPhantomMesh(raw, o, &cr);
  INFO(cr.summary());
  const MeshErrorReport e = meshError(mesh, scene.config().phantom,
                                      [](const Eigen::Vector3d& p) { return p.z() > 0.003; });
  INFO("rms " << e.rms_m * 1e3 << " p95 " << e.p95_m * 1e3 << " coverage " << e.coverage);
  REQUIRE(mesh.triangles.size() <= 100000);
  REQUIRE(e.rms_m < 0.0005);
  REQUIRE(e.p95_m < 0.0015);
  REQUIRE(e.coverage > 0.95);
}
