// The tracked recorder on the sim board's robot: each frame's base_T_image equals the FK of the
// probe frame at the frame's own time (between the 1 kHz robot samples) times probe_T_image;
// late robot samples resolve waiting frames; frames without a bracketing pose are INVALID.
#include <catch2/catch.hpp>

#include <cmath>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"
#include "ultrasound/recording/fk_probe_pose.hpp"
#include "ultrasound/recording/probe_calibration.hpp"
#include "ultrasound/recording/tracked_recorder.hpp"

using namespace ius;
using namespace ius::ultrasound;

namespace {

// A smooth joint motion around the ready pose.
model::JointVector jointsAt(double t) {
  model::JointVector q;
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  for (int j = 0; j < model::kDof; ++j) q(j) += 0.2 * std::sin(0.8 * t + 0.5 * j);
  return q;
}

UsImage smallImage(std::uint8_t fill) {
  UsImage image;
  image.width = 16;
  image.height = 8;
  image.spacing_x_m = 0.15e-3;
  image.spacing_y_m = 0.1e-3;
  image.pixels.assign(16 * 8, fill);
  return image;
}

}  // namespace

TEST_CASE("Default probe calibration centres the image on the face with depth along tcp z") {
  const Eigen::Isometry3d probe_T_image = defaultProbeTImage(256, 0.15e-3);
  const Eigen::Vector3d first = probe_T_image * Eigen::Vector3d(0, 0, 0);
  const Eigen::Vector3d last = probe_T_image * Eigen::Vector3d(255 * 0.15e-3, 0, 0);
  REQUIRE((first + last).norm() < 1e-15);  // symmetric about the face centre
  REQUIRE(last.x() == Approx(0.5 * 255 * 0.15e-3));
  const Eigen::Vector3d deep = probe_T_image * Eigen::Vector3d(0, 0.04, 0) - first;
  REQUIRE((deep - Eigen::Vector3d(0, 0, 0.04)).norm() < 1e-15);
  REQUIRE(probe_T_image.linear().determinant() == Approx(1.0));
  REQUIRE_NOTHROW(checkProbeTImage(probe_T_image, "ultrasound.probe_T_image"));
  Eigen::Isometry3d far = probe_T_image;
  far.translation().z() = 0.5;
  REQUIRE_THROWS_WITH(checkProbeTImage(far, "ultrasound.probe_T_image"),
                      Catch::Contains("ultrasound.probe_T_image"));
}

TEST_CASE("Recorded frames carry FK at the frame time times the probe calibration") {
  const board::Board b = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  const model::Model robot = model::buildModel(b);
  FkProbePose fk(robot);
  const Eigen::Isometry3d probe_T_image = defaultProbeTImage(16, 0.15e-3);
  TrackedRecorder recorder(probe_T_image);

  // Robot at 1 kHz; frames at 40 Hz, 0.3 ms off the robot's ticks. Frames are added as soon
  // as they are grabbed, before the robot sample after them exists.
  const double frame_period = 0.025;
  double next_frame = 0.0103;
  for (int tick = 0; tick <= 1000; ++tick) {
    const double t = tick * 1e-3;
    while (next_frame < t) {
      recorder.addFrame(smallImage(static_cast<std::uint8_t>(recorder.frames().size())), next_frame,
                        {1, 2, 3, 0.1, 0.2, 0.3}, {0.01, -0.02, 0.003, 0.4});
      next_frame += frame_period;
    }
    recorder.addProbePose(t, fk(jointsAt(t)));
    REQUIRE(recorder.resolvedCount() == recorder.frames().size());
  }
  const std::vector<RecordedFrame> frames = recorder.finish();
  REQUIRE(frames.size() == 40);
  double worst_translation = 0.0, worst_rotation = 0.0;
  for (const RecordedFrame& recorded : frames) {
    REQUIRE(recorded.frame.pose_valid);
    const Eigen::Isometry3d truth = fk(jointsAt(recorded.frame.timestamp_s)) * probe_T_image;
    worst_translation =
        std::max(worst_translation,
                 (recorded.frame.base_T_image.translation() - truth.translation()).norm());
    worst_rotation = std::max(
        worst_rotation,
        Eigen::AngleAxisd(truth.linear().transpose() * recorded.frame.base_T_image.linear())
            .angle());
    REQUIRE(recorded.wrench[2] == 3.0);
    REQUIRE(recorded.rho[3] == 0.4);
  }
  // Interpolation error between 1 ms samples of a smooth motion (acceleration ~0.1 m/s^2):
  // a^2 dt^2 / 8 ~ 1e-8 m; the frame-time lag alone (0.3 ms at ~0.1 m/s) would be 3e-5 m.
  REQUIRE(worst_translation < 1e-7);
  REQUIRE(worst_rotation < 1e-6);
}

TEST_CASE("Frames outside the robot samples or left waiting are INVALID") {
  TrackedRecorder recorder(defaultProbeTImage(16, 0.15e-3), 0.05);
  recorder.addFrame(smallImage(1), 0.5, {}, {});  // before any robot sample
  Eigen::Isometry3d base_T_probe = Eigen::Isometry3d::Identity();
  base_T_probe.translation() = Eigen::Vector3d(0.4, 0.0, 0.2);
  recorder.addProbePose(1.0, base_T_probe);
  REQUIRE(recorder.resolvedCount() == 1);
  REQUIRE_FALSE(recorder.frames()[0].frame.pose_valid);
  recorder.addFrame(smallImage(2), 1.0, {}, {});  // exactly on the sample
  REQUIRE(recorder.frames()[1].frame.pose_valid);
  recorder.addFrame(smallImage(3), 1.02, {}, {});  // waits for the next sample
  REQUIRE(recorder.resolvedCount() == 2);
  recorder.addProbePose(1.5, base_T_probe);  // 0.5 s later: a tracking gap
  REQUIRE_FALSE(recorder.frames()[2].frame.pose_valid);
  recorder.addFrame(smallImage(4), 1.6, {}, {});  // never gets a later sample
  const std::vector<RecordedFrame> frames = recorder.finish();
  REQUIRE(frames.size() == 4);
  REQUIRE_FALSE(frames[3].frame.pose_valid);
  REQUIRE(frames[1].frame.base_T_image.isApprox(base_T_probe * defaultProbeTImage(16, 0.15e-3)));
  REQUIRE_THROWS_WITH(recorder.addFrame(smallImage(5), std::nan(""), {}, {}),
                      Catch::Contains("timestamp_s"));
}

TEST_CASE("The sim board's probe calibration is the default one for its image") {
  const board::Board b = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  REQUIRE(b.ultrasound.has_value());
  const board::Ultrasound& us = *b.ultrasound;
  const Eigen::Isometry3d from_board = probeTImageFromBoard(us.probe);
  const Eigen::Isometry3d nominal =
      defaultProbeTImage(us.display.width, us.probe.aperture_m / us.display.width);
  REQUIRE((from_board.linear() - nominal.linear()).norm() < 1e-6);
  REQUIRE((from_board.translation() - nominal.translation()).norm() < 1e-6);
}
