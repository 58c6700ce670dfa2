#include <catch2/catch.hpp>

#include <random>

#include "perception/core/pose.hpp"
#include "perception/localise/marker_plane.hpp"
#include "perception/localise/plane_fit.hpp"
#include "perception/scene/rgbd_renderer.hpp"
#include "scene_fixture.hpp"

using namespace ius::perception;
using namespace ius::perception::testing;

namespace {

RgbdFrame frameFrom(const RenderedFrame& r, const Eigen::Isometry3d& believed_pose) {
  RgbdFrame f;
  f.color = r.color;
  f.depth = r.depth;
  f.base_T_camera = believed_pose;
  return f;
}

}  // namespace

TEST_CASE("Plane fit recovers an analytic plane and reports residuals") {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1e-4);
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, -0.2, 1.0).normalized();
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 400; ++i) {
    pts.push_back(Eigen::Vector3d(1, 2, 3) + (i % 20) * 0.01 * e1 + (i / 20) * 0.01 * e2 +
                  noise(rng) * n);
  }
  const FittedPlane p = fitPlane(pts);
  REQUIRE(std::abs(p.normal.dot(n)) > std::cos(1e-3));
  REQUIRE(p.rms_m == Approx(1e-4).epsilon(0.15));
  REQUIRE_THROWS_WITH(fitPlane({Eigen::Vector3d::Zero()}), Catch::Contains("at least 3"));
}

TEST_CASE("Marker plane: centre within 1 mm and normal within 0.5 deg over 20 seeds") {
  const SimScene scene(testSceneConfig());
  const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
  const MarkerPlaneLocaliser localiser(CameraIntrinsics{}, markerOptionsFromBoard(testMarkers()));
  const Eigen::Vector3d true_centre = scene.markerCentre();
  double worst_centre = 0, worst_normal = 0;
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    const Eigen::Vector3d eye = kPhantomCentre + Eigen::Vector3d(u(rng) - 0.05, u(rng), 0.42);
    const Eigen::Isometry3d pose = lookAt(eye, kPhantomCentre);
    const PlaneEstimate est = localiser.localise(frameFrom(renderer.render(pose, seed), pose));
    worst_centre = std::max(worst_centre, (est.centre - true_centre).norm());
    worst_normal =
        std::max(worst_normal, std::acos(std::min(1.0, est.normal.dot(Eigen::Vector3d::UnitZ()))));
    REQUIRE(est.corner_residuals_m.size() == 16);
    REQUIRE(est.markers.size() == 4);
    // Each detected corner lies near its true position.
    for (size_t m = 0; m < 4; ++m) {
      const auto truth = scene.markerCorners(static_cast<int>(m));
      for (int k = 0; k < 4; ++k) REQUIRE((est.markers[m].corners[k] - truth[k]).norm() < 0.002);
    }
  }
  INFO("worst centre " << worst_centre * 1e3 << " mm, normal " << worst_normal * 180 / M_PI
                       << " deg");
  REQUIRE(worst_centre < 0.001);
  REQUIRE(worst_normal * 180 / M_PI < 0.5);
}

TEST_CASE("Marker plane: a hand-eye error moves the estimate by that error") {
  const SimScene scene(testSceneConfig());
  const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
  const MarkerPlaneLocaliser localiser(CameraIntrinsics{}, markerOptionsFromBoard(testMarkers()));
  const Eigen::Isometry3d pose =
      lookAt(kPhantomCentre + Eigen::Vector3d(-0.05, 0, 0.42), kPhantomCentre);
  const Eigen::Isometry3d error =
      perturbation(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.004, 0, 0));
  const RenderedFrame r = renderer.render(pose, 5);
  const PlaneEstimate good = localiser.localise(frameFrom(r, pose));
  const PlaneEstimate shifted = localiser.localise(frameFrom(r, pose * error));
  const Eigen::Vector3d expected_shift = pose.linear() * Eigen::Vector3d(0.004, 0, 0);
  REQUIRE((shifted.centre - good.centre - expected_shift).norm() < 1e-6);
}

TEST_CASE(
    "Marker plane: one missing marker localises from three and two missing is a clear error") {
  SceneConfig config = testSceneConfig();
  config.markers.erase(config.markers.begin() + 2);  // id 2 is gone
  const MarkerPlaneLocaliser localiser(CameraIntrinsics{}, markerOptionsFromBoard(testMarkers()));
  const Eigen::Isometry3d pose =
      lookAt(kPhantomCentre + Eigen::Vector3d(-0.05, 0, 0.42), kPhantomCentre);
  {
    const SimScene scene(config);
    const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
    const PlaneEstimate est = localiser.localise(frameFrom(renderer.render(pose, 1), pose));
    REQUIRE(est.markers.size() == 3);
    REQUIRE(est.missing_ids == std::vector<int>{2});
    REQUIRE_THAT(est.report(), Catch::Contains("not detected: 2"));
    REQUIRE((est.centre - scene.markerCentre()).norm() < 0.001);
  }
  config.markers.erase(config.markers.begin());  // and id 0
  const SimScene scene(config);
  const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
  REQUIRE_THROWS_WITH(localiser.localise(frameFrom(renderer.render(pose, 1), pose)),
                      Catch::Contains("not detected: 0 2 "));
}

TEST_CASE("Marker plane: a residual above the bound is a clear error") {
  // Lift one marker 5 mm off the table: the 16 corners are no longer coplanar.
  SceneConfig config = testSceneConfig();
  const SimScene flat(config);
  MarkerPlaneOptions options = markerOptionsFromBoard(testMarkers());
  const Eigen::Isometry3d pose =
      lookAt(kPhantomCentre + Eigen::Vector3d(-0.05, 0, 0.42), kPhantomCentre);
  const RgbdRenderer renderer(flat, CameraIntrinsics{}, DepthNoiseModel{});
  const RenderedFrame r = renderer.render(pose, 2);
  // Fake the lift by corrupting the depth under marker 0 (+5 mm).
  RgbdFrame f = frameFrom(r, pose);
  const auto corners = flat.markerCorners(0);
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& c : corners) {
    const Eigen::Vector2d px = CameraIntrinsics{}.project(pose.inverse() * c);
    lo = lo.cwiseMin(px);
    hi = hi.cwiseMax(px);
  }
  for (int v = int(lo.y()) - 20; v < int(hi.y()) + 20; ++v)
    for (int u = int(lo.x()) - 20; u < int(hi.x()) + 20; ++u)
      if (f.depth.at<std::uint16_t>(v, u) > 0) f.depth.at<std::uint16_t>(v, u) -= 8;
  const MarkerPlaneLocaliser localiser(CameraIntrinsics{}, options);
  REQUIRE_THROWS_WITH(localiser.localise(f), Catch::Contains("exceeds the bound"));
}
