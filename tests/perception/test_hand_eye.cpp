#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <unistd.h>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"
#include "perception/calib/aruco_grid_board.hpp"
#include "perception/calib/hand_eye.hpp"
#include "perception/calib/sim_hand_eye.hpp"
#include "perception/core/pose.hpp"
#include "perception/scene/rgbd_renderer.hpp"
#include "scene_fixture.hpp"

using namespace ius;
using namespace ius::perception;

namespace {

double angleDeg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI;
}

Eigen::Isometry3d randomPose(std::mt19937& rng, double t_scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return perturbation(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.5,
                      Eigen::Vector3d(u(rng), u(rng), u(rng)) * t_scale);
}

}  // namespace

TEST_CASE("rpy from rotation inverts the board's rpy convention") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0), p(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d rpy(u(rng), p(rng), u(rng));
    const Eigen::Matrix3d R = model::rotationFromRpy(rpy);
    const Eigen::Vector3d back = rpyFromRotation(R);
    REQUIRE((model::rotationFromRpy(back) - R).norm() < 1e-9);
    REQUIRE((back - rpy).norm() < 1e-9);
  }
  // Gimbal lock (pitch +-90 deg) still gives the same rotation.
  const Eigen::Matrix3d locked = model::rotationFromRpy(Eigen::Vector3d(0.3, M_PI / 2, -0.2));
  REQUIRE((model::rotationFromRpy(rpyFromRotation(locked)) - locked).norm() < 1e-9);
}

TEST_CASE("Hand-eye from exact synthetic poses recovers the mount, every method") {
  std::mt19937 rng(11);  // rotations between poses up to ~80 deg, as a robot would move
  const Eigen::Isometry3d X =
      perturbation(Eigen::Vector3d(0.1, -0.2, 1.4), Eigen::Vector3d(0.075, -0.01, 0.045));
  const Eigen::Isometry3d base_T_board = randomPose(rng, 0.5);
  std::vector<HandEyeSample> samples;
  for (int i = 0; i < 10; ++i) {
    HandEyeSample s;
    s.base_T_flange = randomPose(rng, 0.4);
    s.camera_T_board = (s.base_T_flange * X).inverse() * base_T_board;
    samples.push_back(s);
  }
  for (HandEyeMethod m : {HandEyeMethod::kTsai, HandEyeMethod::kPark, HandEyeMethod::kHoraud,
                          HandEyeMethod::kAndreff, HandEyeMethod::kDaniilidis}) {
    const HandEyeResult r = solveHandEye(samples, m);
    INFO("method " << int(m));
    REQUIRE((r.flange_T_camera.translation() - X.translation()).norm() < 1e-6);
    REQUIRE(angleDeg(r.flange_T_camera.linear().transpose() * X.linear()) < 1e-4);
    REQUIRE(r.board_translation_max_m < 1e-6);
    REQUIRE((r.base_T_board.translation() - base_T_board.translation()).norm() < 1e-6);
  }
  // Too few poses, or poses that do not rotate, are rejected with the reason.
  REQUIRE_THROWS_WITH(solveHandEye({samples[0], samples[1]}), Catch::Contains("at least 3"));
  std::vector<HandEyeSample> translated(3, samples[0]);
  for (int i = 0; i < 3; ++i) translated[i].base_T_flange.translation().x() += 0.05 * i;
  REQUIRE_THROWS_WITH(solveHandEye(translated), Catch::Contains("rotations span only"));
}

TEST_CASE("Grid board pose from a rendered image matches the true camera pose") {
  ArucoGridBoard board;
  const Eigen::Isometry3d base_T_board(Eigen::Translation3d(0.5, 0.0, 0.0));
  SceneConfig c;
  c.table_point = base_T_board.translation();
  c.markers = placeBoard(board, base_T_board);
  c.phantom = testing::sphericalCap(Eigen::Vector3d(0.5, 0, -0.3), 0.01, 0.005, 4, 8);
  const SimScene scene(c);
  const CameraIntrinsics k;
  const RgbdRenderer renderer(scene, k, DepthNoiseModel{});
  const Eigen::Isometry3d pose =
      testing::lookAt(Eigen::Vector3d(0.40, 0.08, 0.33), Eigen::Vector3d(0.5, 0.0, 0.0)) *
      Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  const BoardPose seen = estimateBoardPose(renderer.render(pose, 7).color, k, board);
  INFO(seen.error);
  REQUIRE(seen.ok());
  REQUIRE(seen.markers == board.markerCount());
  REQUIRE(seen.reprojection_rms_px < 0.3);
  const Eigen::Isometry3d truth = pose.inverse() * base_T_board;
  REQUIRE((seen.camera_T_board.translation() - truth.translation()).norm() < 0.001);
  REQUIRE(angleDeg(seen.camera_T_board.linear().transpose() * truth.linear()) < 0.3);
  // Looking away: no board, and the error says how many markers were seen.
  const Eigen::Isometry3d away =
      testing::lookAt(Eigen::Vector3d(0.5, 0.0, 0.3), Eigen::Vector3d(1.5, 0.0, 0.3));
  const BoardPose none = estimateBoardPose(renderer.render(away, 8).color, k, board);
  REQUIRE_FALSE(none.ok());
  REQUIRE_THAT(none.error, Catch::Contains("0 of 20 markers"));
  ArucoGridBoard bad = board;
  bad.first_id = 40;
  REQUIRE_THROWS_WITH(validateBoard(bad), Catch::Contains("DICT_4X4_50"));
}

TEST_CASE("Hand-eye on the sim: known mount error recovered within 1 mm and 0.2 deg") {
  const board::Board b = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  HandEyeSimOptions o;
  o.poses = 14;
  o.marker_supersampling = 2;  // keeps the sanitizer run short
  o.mount_error = perturbation(Eigen::Vector3d(0.6, -0.8, 1.0) * (M_PI / 180.0),
                               Eigen::Vector3d(0.003, -0.002, 0.004));
  const HandEyeCapture capture = captureHandEyeSim(b, o);
  INFO(capture.skipped.size() << " skipped" << (capture.skipped.empty() ? "" : ": ")
                              << (capture.skipped.empty() ? "" : capture.skipped.front()));
  REQUIRE(capture.samples.size() >= 10);
  const HandEyeResult r = solveHandEye(capture.samples);
  INFO(r.report());
  const Eigen::Isometry3d& truth = capture.true_flange_T_camera;
  const double t_err = (r.flange_T_camera.translation() - truth.translation()).norm();
  const double r_err = angleDeg(r.flange_T_camera.linear().transpose() * truth.linear());
  INFO("translation error " << t_err * 1e3 << " mm, rotation error " << r_err << " deg");
  REQUIRE(t_err < 0.001);
  REQUIRE(r_err < 0.2);
  // The nominal mount is off by more than the bounds: the test can tell the two apart.
  REQUIRE((capture.nominal_flange_T_camera.translation() - truth.translation()).norm() > 0.004);
  // The YAML line holds the estimate and reads back through the board's rpy convention.
  const std::string yaml = toolFrameYaml("camera", r.flange_T_camera, r.report());
  REQUIRE_THAT(yaml, Catch::Contains("camera: {xyz: ["));
  REQUIRE_THAT(yaml, Catch::StartsWith("# hand-eye over"));
  const board::Offset off = offsetFromIsometry(r.flange_T_camera);
  REQUIRE((model::rotationFromRpy(off.rpy) - r.flange_T_camera.linear()).norm() < 1e-9);
}

TEST_CASE("The camera line pastes into board.yaml and loads back as the calibrated mount") {
  namespace fs = std::filesystem;
  const fs::path source = fs::path(IUS_BOARDS_DIR) / "sim";
  const fs::path dir =
      fs::temp_directory_path() / ("ius_handeye_board_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Everything the board refers to (URDF, phantom, ...) beside the edited board.yaml.
  for (const auto& entry : fs::directory_iterator(source)) {
    if (entry.is_regular_file() && entry.path().filename() != "board.yaml")
      fs::copy_file(entry.path(), dir / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
  }
  const Eigen::Isometry3d mount =
      perturbation(Eigen::Vector3d(0.01, -0.02, 0.03), Eigen::Vector3d(0.0761, -0.0012, 0.0468));
  const std::string line = toolFrameYaml("camera", mount, "calibrated\nover 12 poses");
  std::ifstream in(source / "board.yaml");
  std::ofstream out(dir / "board.yaml");
  int replaced = 0;
  for (std::string l; std::getline(in, l);) {
    if (l.find("    camera:    {xyz:") == 0) {
      // Paste: the comment and frame lines, indented as the frames block.
      std::istringstream pasted(line);
      for (std::string p; std::getline(pasted, p);) out << "    " << p << '\n';
      ++replaced;
    } else {
      out << l << '\n';
    }
  }
  out.close();
  REQUIRE(replaced == 1);
  const board::Board b = board::loadBoard(dir);
  const board::ToolFrame* camera = b.frame("camera");
  REQUIRE(camera);
  REQUIRE((camera->on_flange.xyz - mount.translation()).norm() < 1e-6);
  REQUIRE((model::rotationFromRpy(camera->on_flange.rpy) - mount.linear()).norm() < 1e-5);
  fs::remove_all(dir);
}
