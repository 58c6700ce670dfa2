#include <catch2/catch.hpp>

#include <random>

#include <opencv2/aruco.hpp>

#include "perception/core/aruco_dictionary.hpp"
#include "perception/scene/rgbd_renderer.hpp"
#include "perception/scene/triangle_bvh.hpp"
#include "test_meshes.hpp"

using namespace ius::perception;
using ius::perception::testing::sphericalCap;

namespace {

SceneConfig testScene() {
  ius::board::Markers markers;
  markers.dictionary = "DICT_4X4_50";
  markers.size_m = 0.04;
  markers.ids = {0, 1, 2, 3};
  const Eigen::Vector3d centre(0.5, 0.0, 0.0);
  return defaultSceneConfig(markers, sphericalCap(centre, 0.08, 0.04, 30, 60), centre, 0.11);
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

}  // namespace

TEST_CASE("BVH ray hits and closest points match brute force") {
  const Mesh mesh = sphericalCap(Eigen::Vector3d(0, 0, 0), 0.1, 0.05, 12, 24);
  const TriangleBvh bvh(mesh);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d o(u(rng), u(rng), 0.3);
    const Eigen::Vector3d d(u(rng), u(rng), -1.0);
    // Brute force: every triangle via the plane equation and inside test.
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]],
                            c = mesh.vertices[t[2]];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double den = n.dot(d);
      if (std::abs(den) < 1e-15) continue;
      const double tt = n.dot(a - o) / den;
      const Eigen::Vector3d p = o + tt * d;
      const bool inside = (b - a).cross(p - a).dot(n) >= 0 && (c - b).cross(p - b).dot(n) >= 0 &&
                          (a - c).cross(p - c).dot(n) >= 0;
      if (inside && tt > 0 && tt < best) best = tt;
    }
    const RayHit hit = bvh.intersect(o, d);
    if (std::isfinite(best)) {
      REQUIRE(hit.hit());
      REQUIRE(hit.t == Approx(best).margin(1e-9));
    } else {
      REQUIRE_FALSE(hit.hit());
    }
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    double brute = std::numeric_limits<double>::infinity();
    for (const auto& v : mesh.vertices) brute = std::min(brute, (v - q).norm());
    const ClosestPoint cp = bvh.closest(q);
    REQUIRE(cp.distance <= brute + 1e-12);  // never farther than the nearest vertex
    REQUIRE(cp.distance == Approx((cp.point - q).norm()).margin(1e-12));
  }
  REQUIRE_THROWS_WITH(TriangleBvh(Mesh{}), Catch::Contains("no triangles"));
}

TEST_CASE("Rendered depth is the analytic plane depth, noise has the D435 RMS") {
  const SimScene scene(testScene());
  CameraIntrinsics k;
  DepthNoiseModel noise;
  noise.enabled = false;
  const Eigen::Isometry3d pose =
      lookAt(Eigen::Vector3d(0.5, 0.2, 0.35), Eigen::Vector3d(0.5, 0.0, 0.0));
  const RgbdRenderer exact(scene, k, noise);
  const RenderedFrame f = exact.render(pose, 1);
  // A table pixel: depth equals the analytic ray-plane intersection.
  int checked = 0;
  for (int v = 0; v < k.height; v += 37) {
    for (int u = 0; u < k.width; u += 41) {
      const Eigen::Vector3d d = pose.linear() * k.ray(u, v);
      const double t = -pose.translation().z() / d.z();
      const Eigen::Vector3d p = pose.translation() + t * d;
      if (t <= 0 || (p - Eigen::Vector3d(0.5, 0, 0)).head<2>().norm() < 0.09) continue;
      REQUIRE(f.true_depth.at<float>(v, u) == Approx(t).epsilon(1e-5));
      ++checked;
    }
  }
  REQUIRE(checked > 20);
  // Noise: compare noisy and true depth over many pixels (quantisation adds step^2/12).
  DepthNoiseModel d435;
  const RgbdRenderer noisy(scene, k, d435);
  const RenderedFrame g = noisy.render(pose, 7);
  const RenderedFrame g2 = noisy.render(pose, 7);
  REQUIRE(cv::norm(g.depth, g2.depth, cv::NORM_INF) == 0);  // seeded
  double sum2 = 0, expected = 0;
  int n = 0, holes = 0, valid_true = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double z = g.true_depth.at<float>(v, u);
      if (z <= 0) continue;
      ++valid_true;
      const int raw = g.depth.at<std::uint16_t>(v, u);
      if (raw == 0) {
        ++holes;
        continue;
      }
      sum2 += std::pow(raw * 0.001 - z, 2);
      expected += std::pow(noisy.depthRms(z), 2) + 1e-6 / 12;
      ++n;
    }
  }
  REQUIRE(n > 100000);
  REQUIRE(std::sqrt(sum2 / n) == Approx(std::sqrt(expected / n)).epsilon(0.05));
  REQUIRE(holes > 0);  // edges of the cap and grazing rim
  REQUIRE(holes < valid_true / 10);
  REQUIRE(noisy.depthRms(0.30) == Approx(0.30 * 0.30 * 0.08 / (386.0 * 0.05)));
}

TEST_CASE("Rendered colour shows all four markers to OpenCV aruco") {
  const SimScene scene(testScene());
  const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
  const RenderedFrame f =
      renderer.render(lookAt(Eigen::Vector3d(0.45, 0.05, 0.40), Eigen::Vector3d(0.5, 0, 0)), 11);
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::aruco::detectMarkers(f.color, arucoDictionary("DICT_4X4_50"), corners, ids);
  std::sort(ids.begin(), ids.end());
  REQUIRE(ids == std::vector<int>{0, 1, 2, 3});
}

TEST_CASE("Scene rejects a bad dictionary and marker size") {
  SceneConfig c = testScene();
  c.dictionary = "DICT_9X9_1";
  REQUIRE_THROWS_WITH(SimScene(c), Catch::Contains("DICT_9X9_1"));
  c = testScene();
  c.marker_size_m = -1;
  REQUIRE_THROWS_WITH(SimScene(c), Catch::Contains("markers.size_m"));
}
