// Marker detection on its own, board ids and duplicates, grey/BGRA input, lens distortion and
// the PnP fallback over a depth hole (issue 14, items 6 to 8).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "perception/localise/marker_detector.hpp"
#include "perception/localise/marker_plane.hpp"
#include "perception/scene/rgbd_renderer.hpp"
#include "scene_fixture.hpp"

using namespace ius::perception;
using namespace ius::perception::testing;

namespace {

RgbdFrame frameFrom(const RenderedFrame& r, const Eigen::Isometry3d& pose) {
  RgbdFrame f;
  f.color = r.color;
  f.depth = r.depth;
  f.base_T_camera = pose;
  return f;
}

// Six DICT_6X6_250 markers: the board's 0-3 at the corners, id 17 (not on the board) and a
// second print of id 2 beside the cap.
SceneConfig sixMarkerScene() {
  ius::board::Markers m = testMarkers();
  m.dictionary = "DICT_6X6_250";
  SceneConfig config = defaultSceneConfig(
      m, sphericalCap(kPhantomCentre, kCapRadius, kCapHeight, 30, 60), kPhantomCentre, 0.11);
  MarkerPlacement extra;
  extra.id = 17;
  extra.centre = kPhantomCentre + Eigen::Vector3d(0.0, 0.115, 0);
  config.markers.push_back(extra);
  extra.id = 2;
  extra.centre = kPhantomCentre + Eigen::Vector3d(0.0, -0.115, 0);
  config.markers.push_back(extra);
  return config;
}

MarkerPlaneOptions sixMarkerOptions() {
  ius::board::Markers m = testMarkers();
  m.dictionary = "DICT_6X6_250";
  return markerOptionsFromBoard(m);
}

const Eigen::Isometry3d kSurvey =
    lookAt(kPhantomCentre + Eigen::Vector3d(-0.04, 0.01, 0.42), kPhantomCentre);

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace

TEST_CASE("Marker detection alone: six markers with ids corners and PnP poses") {
  const SimScene scene(sixMarkerScene());
  const CameraIntrinsics k;
  const RgbdRenderer renderer(scene, k, DepthNoiseModel{});
  const RenderedFrame r = renderer.render(kSurvey, 3);
  MarkerDetectorOptions o;
  o.dictionary = "DICT_6X6_250";
  o.marker_size_m = 0.04;
  const MarkerDetector detector(k, o);
  const std::vector<DetectedMarker> found = detector.detect(r.color);
  std::vector<int> ids;
  for (const auto& d : found) ids.push_back(d.id);
  std::sort(ids.begin(), ids.end());
  REQUIRE(ids == std::vector<int>{0, 1, 2, 2, 3, 17});
  const Eigen::Isometry3d camera_T_base = kSurvey.inverse();
  for (const auto& d : found) {
    // The scene marker this detection is (nearest centre in the image).
    int best = -1;
    double best_px = 1e9;
    for (int m = 0; m < int(scene.config().markers.size()); ++m) {
      const Eigen::Vector2d c = k.project(camera_T_base * scene.config().markers[m].centre);
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const auto& p : d.pixels) mean += p / 4;
      if ((c - mean).norm() < best_px) {
        best_px = (c - mean).norm();
        best = m;
      }
    }
    REQUIRE(scene.config().markers[best].id == d.id);
    const auto truth = scene.markerCorners(best);
    for (int c = 0; c < 4; ++c) {
      REQUIRE((k.project(camera_T_base * truth[c]) - d.pixels[c]).norm() < 0.5);
    }
    REQUIRE(d.has_pose);
    const Eigen::Vector3d true_centre = camera_T_base * scene.config().markers[best].centre;
    INFO("marker " << d.id << " PnP range error "
                   << (d.camera_T_marker.translation() - true_centre).norm() * 1e3 << " mm, sigma "
                   << d.range_sigma_m * 1e3 << " mm");
    REQUIRE((d.camera_T_marker.translation() - true_centre).norm() < 0.004);
    REQUIRE(d.range_sigma_m > 0.0);
    REQUIRE(d.range_sigma_m < 0.003);
    // One of the two IPPE poses has the marker's normal (the table's, toward the camera).
    const Eigen::Vector3d true_normal = camera_T_base.linear() * Eigen::Vector3d::UnitZ();
    REQUIRE(std::min(angleDeg(d.camera_T_marker.linear().col(2), true_normal),
                     angleDeg(d.alternative.linear().col(2), true_normal)) < 3.0);
  }
}

TEST_CASE("Marker plane: ids off the board ignored and a duplicate named and left out") {
  const SimScene scene(sixMarkerScene());
  const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
  const MarkerPlaneLocaliser localiser(CameraIntrinsics{}, sixMarkerOptions());
  const PlaneEstimate est = localiser.localise(frameFrom(renderer.render(kSurvey, 4), kSurvey));
  INFO(est.report());
  REQUIRE(est.markers.size() == 3);
  REQUIRE(est.markers[0].id == 0);
  REQUIRE(est.markers[1].id == 1);
  REQUIRE(est.markers[2].id == 3);
  REQUIRE(est.duplicate_ids == std::vector<int>{2});
  REQUIRE(est.ignored_ids == std::vector<int>{17});
  REQUIRE(est.missing_ids.empty());
  REQUIRE_THAT(est.report(), Catch::Contains("detected more than once (not used): 2") &&
                                 Catch::Contains("ignored (not on the board): 17"));
  // Localised from the three: centre of those three markers, the table's normal.
  Eigen::Vector3d truth = Eigen::Vector3d::Zero();
  for (int m : {0, 1, 3}) truth += scene.config().markers[m].centre / 3.0;
  REQUIRE((est.centre - truth).norm() < 0.001);
  REQUIRE(angleDeg(est.normal, Eigen::Vector3d::UnitZ()) < 0.5);
  REQUIRE(est.corner_residuals_m.size() == 12);
  REQUIRE(est.max_residual_m < 0.0015);
}

TEST_CASE(
    "Marker plane: fewer than three usable board markers names the missing and the twice seen") {
  SceneConfig config = sixMarkerScene();
  config.markers.erase(config.markers.begin() + 1);  // id 1 gone: 0 and 3 usable, 2 twice
  const SimScene scene(config);
  const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
  const MarkerPlaneLocaliser localiser(CameraIntrinsics{}, sixMarkerOptions());
  REQUIRE_THROWS_WITH(localiser.localise(frameFrom(renderer.render(kSurvey, 5), kSurvey)),
                      Catch::Contains("2 of the board's 4 markers usable") &&
                          Catch::Contains("not detected: 1 ") &&
                          Catch::Contains("detected more than once: 2 ") && Catch::Contains("17"));
}

TEST_CASE(
    "Marker plane: grey (IR) and BGRA images localise as BGR does and other types are refused") {
  const SimScene scene(testSceneConfig());
  const RgbdRenderer renderer(scene, CameraIntrinsics{}, DepthNoiseModel{});
  const MarkerPlaneLocaliser localiser(CameraIntrinsics{}, markerOptionsFromBoard(testMarkers()));
  RgbdFrame bgr = frameFrom(renderer.render(kSurvey, 6), kSurvey);
  const PlaneEstimate reference = localiser.localise(bgr);
  RgbdFrame grey = bgr, bgra = bgr;
  cv::cvtColor(bgr.color, grey.color, cv::COLOR_BGR2GRAY);
  cv::cvtColor(bgr.color, bgra.color, cv::COLOR_BGR2BGRA);
  REQUIRE(grey.color.type() == CV_8UC1);
  REQUIRE(bgra.color.type() == CV_8UC4);
  for (const RgbdFrame* f : {&grey, &bgra}) {
    const PlaneEstimate est = localiser.localise(*f);
    REQUIRE(est.markers.size() == 4);
    REQUIRE((est.centre - reference.centre).norm() < 1e-6);
    REQUIRE(angleDeg(est.normal, reference.normal) < 1e-4);
  }
  RgbdFrame bad = bgr;
  bgr.color.convertTo(bad.color, CV_16UC3, 256);
  REQUIRE_THROWS_WITH(localiser.localise(bad), Catch::Contains("is not CV_8UC1 (grey)"));
}

TEST_CASE("Distortion: projection inverts back-projection and matches OpenCV") {
  CameraIntrinsics k;
  k.distortion = {-0.12, 0.05, 0.001, -0.0015, 0.01};
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << -0.12, 0.05, 0.001, -0.0015, 0.01);
  for (int v = 0; v < k.height; v += 40) {
    for (int u = 0; u < k.width; u += 40) {
      const Eigen::Vector3d ray = k.ray(u, v);
      REQUIRE((k.project(ray * 0.7) - Eigen::Vector2d(u, v)).norm() < 1e-6);
      std::vector<cv::Point3d> object{{ray.x(), ray.y(), 1.0}};
      std::vector<cv::Point2d> image;
      cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, image);
      REQUIRE(std::abs(image[0].x - u) < 1e-6);
      REQUIRE(std::abs(image[0].y - v) < 1e-6);
    }
  }
}

TEST_CASE("Distortion: a plane rendered through a distorting lens is recovered with the model") {
  const SimScene scene(testSceneConfig());
  CameraIntrinsics lens;
  lens.distortion = {-0.15, 0.06, 0.0008, -0.0012, 0.0};
  const RgbdRenderer renderer(scene, lens, DepthNoiseModel{});
  const RgbdFrame f = frameFrom(renderer.render(kSurvey, 7), kSurvey);
  const Eigen::Vector3d truth = scene.markerCentre();
  const PlaneEstimate with_model =
      MarkerPlaneLocaliser(lens, markerOptionsFromBoard(testMarkers())).localise(f);
  INFO(with_model.report());
  REQUIRE((with_model.centre - truth).norm() < 0.001);
  REQUIRE(angleDeg(with_model.normal, Eigen::Vector3d::UnitZ()) < 0.5);
  for (size_t m = 0; m < 4; ++m) {
    const auto corners = scene.markerCorners(static_cast<int>(m));
    for (int c = 0; c < 4; ++c)
      REQUIRE((with_model.markers[m].corners[c] - corners[c]).norm() < 0.002);
  }
  // The same frame read as an ideal pinhole: the corners land millimetres off (or the residual
  // check refuses it).
  double pinhole_error = 1.0;
  try {
    const PlaneEstimate pinhole =
        MarkerPlaneLocaliser(CameraIntrinsics{}, markerOptionsFromBoard(testMarkers())).localise(f);
    pinhole_error = 0;
    for (size_t m = 0; m < 4; ++m) {
      const auto corners = scene.markerCorners(static_cast<int>(m));
      for (int c = 0; c < 4; ++c)
        pinhole_error =
            std::max(pinhole_error, (pinhole.markers[m].corners[c] - corners[c]).norm());
    }
  } catch (const LocalisationError&) {
  }
  REQUIRE(pinhole_error > 0.003);
}

TEST_CASE("Depth hole over a marker: its PnP pose is used with its uncertainty and reported") {
  const SimScene scene(testSceneConfig());
  const CameraIntrinsics k;
  const RgbdRenderer renderer(scene, k, DepthNoiseModel{});
  RgbdFrame f = frameFrom(renderer.render(kSurvey, 8), kSurvey);
  // No depth anywhere near marker 1 (a specular or absorbing print).
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& c : scene.markerCorners(1)) {
    const Eigen::Vector2d px = k.project(kSurvey.inverse() * c);
    lo = lo.cwiseMin(px);
    hi = hi.cwiseMax(px);
  }
  cv::rectangle(f.depth, cv::Point(int(lo.x()) - 15, int(lo.y()) - 15),
                cv::Point(int(hi.x()) + 15, int(hi.y()) + 15), cv::Scalar(0), cv::FILLED);
  const MarkerPlaneLocaliser localiser(k, markerOptionsFromBoard(testMarkers()));
  const PlaneEstimate est = localiser.localise(f);
  INFO(est.report());
  REQUIRE(est.markers.size() == 4);
  REQUIRE(est.markers[1].source == CornerSource::kPnp);
  REQUIRE(est.markers[1].depth_pixels == 0);
  REQUIRE(est.markers[1].corner_sigma_m > 0.0);
  for (int m : {0, 2, 3}) REQUIRE(est.markers[m].source == CornerSource::kDepth);
  REQUIRE_THAT(est.report(), Catch::Contains("marker 1") && Catch::Contains("depth hole (0 px)") &&
                                 Catch::Contains("PnP pose, range uncertainty"));
  REQUIRE((est.centre - scene.markerCentre()).norm() < 0.0015);
  REQUIRE(angleDeg(est.normal, Eigen::Vector3d::UnitZ()) < 0.5);
  // The PnP corners are where the marker is, within their uncertainty (3 sigma, at least 2 mm).
  const auto truth = scene.markerCorners(1);
  const double bound = std::max(0.002, 3.0 * est.markers[1].corner_sigma_m);
  for (int c = 0; c < 4; ++c) REQUIRE((est.markers[1].corners[c] - truth[c]).norm() < bound);
}

namespace {

// The sim board with one line of its YAML replaced; returns the load error ("" if it loads).
std::string loadEdited(const std::string& from, const std::string& to) {
  namespace fs = std::filesystem;
  const fs::path source = fs::path(IUS_BOARDS_DIR) / "sim";
  const fs::path dir =
      fs::temp_directory_path() / ("ius_marker_board_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(source)) {
    if (entry.is_regular_file() && entry.path().filename() != "board.yaml")
      fs::copy_file(entry.path(), dir / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
  }
  std::ifstream in(source / "board.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto at = yaml.find(from);
  REQUIRE(at != std::string::npos);
  yaml.replace(at, from.size(), to);
  std::ofstream(dir / "board.yaml") << yaml;
  std::string error;
  try {
    ius::board::loadBoard(dir);
  } catch (const std::exception& e) {
    error = e.what();
  }
  fs::remove_all(dir);
  return error;
}

}  // namespace

TEST_CASE("Board: distortion and detector parameters load and bad values name the field") {
  const ius::board::Board b = ius::board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  REQUIRE(b.camera->distortion == std::array<double, 5>{0, 0, 0, 0, 0});
  REQUIRE(b.markers->detector.corner_refinement == "subpix");
  REQUIRE(b.markers->detector.min_depth_pixels == 50);
  REQUIRE(markerOptionsFromBoard(*b.markers).max_corner_residual_m == 0.0015);
  REQUIRE(
      loadEdited("distortion: [0, 0, 0, 0, 0]", "distortion: [-0.1, 0.02, 0, 0, 0.001]").empty());
  REQUIRE_THAT(loadEdited("distortion: [0, 0, 0, 0, 0]", "distortion: [0.1, 0, 0]"),
               Catch::Contains("sensors.camera.distortion") && Catch::Contains("5 numbers"));
  REQUIRE_THAT(loadEdited("corner_refinement: subpix", "corner_refinement: fancy"),
               Catch::Contains("corner_refinement") && Catch::Contains("fancy"));
  REQUIRE_THAT(loadEdited("ids: [0, 1, 2, 3]", "ids: [0, 1, 1, 3]"),
               Catch::Contains("sensors.markers.ids") && Catch::Contains("distinct"));
  REQUIRE(loadEdited("ids: [0, 1, 2, 3]", "ids: [0, 1, 2]").empty());
}
