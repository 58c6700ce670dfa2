// Pose interpolation: exact at the samples, SLERP + linear between them (checked against the
// analytic pose of a constant-twist motion), the shorter arc, and the gaps and bounds that make
// a frame's pose unknown.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "ultrasound/recording/pose_track.hpp"

using namespace ius::ultrasound;

namespace {

Eigen::Isometry3d pose(double angle_z, const Eigen::Vector3d& translation) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(angle_z, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = translation;
  return p;
}

// A constant angular velocity about a tilted axis and a constant linear velocity: SLERP and
// linear interpolation are exact for it.
Eigen::Isometry3d screwMotion(double t) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(0.7 * t, axis).toRotationMatrix() *
               Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.5, 0.1, 0.2) + t * Eigen::Vector3d(0.01, -0.02, 0.005);
  return p;
}

double rotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

}  // namespace

TEST_CASE("Pose track returns the samples exactly at their timestamps") {
  PoseTrack track(1.0);
  track.add(0.0, pose(0.1, {1, 2, 3}));
  track.add(0.5, pose(0.9, {2, 2, 3}));
  REQUIRE(track.at(0.0)->isApprox(pose(0.1, {1, 2, 3}), 1e-15));
  REQUIRE(track.at(0.5)->isApprox(pose(0.9, {2, 2, 3}), 1e-15));
}

TEST_CASE("Pose track interpolates halfway with SLERP and linear translation") {
  PoseTrack track(1.0);
  track.add(1.0, pose(0.0, {0, 0, 0}));
  track.add(2.0, pose(std::numbers::pi / 2, {0.1, -0.2, 0.3}));
  const Eigen::Isometry3d mid = *track.at(1.5);
  REQUIRE(rotationError(mid, pose(std::numbers::pi / 4, Eigen::Vector3d::Zero())) < 1e-12);
  REQUIRE((mid.translation() - Eigen::Vector3d(0.05, -0.1, 0.15)).norm() < 1e-15);
  const Eigen::Isometry3d quarter = *track.at(1.25);
  REQUIRE(rotationError(quarter, pose(std::numbers::pi / 8, Eigen::Vector3d::Zero())) < 1e-12);
}

TEST_CASE("Pose track matches a constant twist motion between 1 kHz samples") {
  PoseTrack track(0.01);
  for (int i = 0; i <= 2000; ++i) track.add(i * 1e-3, screwMotion(i * 1e-3));
  double worst_rotation = 0.0, worst_translation = 0.0;
  for (int i = 0; i < 500; ++i) {
    const double t = 0.0011 + i * 0.003917;  // off the sample grid
    const Eigen::Isometry3d interpolated = *track.at(t);
    worst_rotation = std::max(worst_rotation, rotationError(interpolated, screwMotion(t)));
    worst_translation = std::max(
        worst_translation, (interpolated.translation() - screwMotion(t).translation()).norm());
  }
  REQUIRE(worst_rotation < 1e-9);
  REQUIRE(worst_translation < 1e-12);
}

TEST_CASE("Pose track interpolates along the shorter arc") {
  // 170 deg then -170 deg about z: the short way is 20 deg through 180 deg.
  PoseTrack track(1.0);
  track.add(0.0, pose(170.0 * std::numbers::pi / 180.0, Eigen::Vector3d::Zero()));
  track.add(1.0, pose(-170.0 * std::numbers::pi / 180.0, Eigen::Vector3d::Zero()));
  REQUIRE(rotationError(*track.at(0.5), pose(std::numbers::pi, Eigen::Vector3d::Zero())) < 1e-12);
}

TEST_CASE("Pose track gives no pose outside the samples or across a gap") {
  PoseTrack track(0.05);
  track.add(1.0, pose(0, Eigen::Vector3d::Zero()));
  track.add(1.01, pose(0, Eigen::Vector3d::Zero()));
  track.add(1.2, pose(0, Eigen::Vector3d::Zero()));  // 190 ms gap: tracking was lost
  REQUIRE_FALSE(track.at(0.99).has_value());
  REQUIRE(track.at(1.005).has_value());
  REQUIRE_FALSE(track.at(1.1).has_value());
  REQUIRE(track.at(1.2).has_value());
  REQUIRE_FALSE(track.at(1.21).has_value());
}

TEST_CASE("Pose track rejects non-increasing times and non-rigid poses naming them") {
  PoseTrack track(0.05);
  track.add(1.0, pose(0, Eigen::Vector3d::Zero()));
  REQUIRE_THROWS_WITH(track.add(1.0, pose(0, Eigen::Vector3d::Zero())),
                      Catch::Contains("does not increase"));
  Eigen::Isometry3d scaled = pose(0, Eigen::Vector3d::Zero());
  scaled.linear() *= 1.1;
  REQUIRE_THROWS_WITH(track.add(2.0, scaled), Catch::Contains("not a rigid transform"));
  REQUIRE_THROWS_WITH(PoseTrack(0.0), Catch::Contains("max_gap_s"));
}

TEST_CASE("Pose track discards old samples but keeps the one bracketing the cut") {
  PoseTrack track(1.0);
  for (int i = 0; i < 10; ++i) track.add(i, pose(0, {double(i), 0, 0}));
  track.discardBefore(4.5);
  REQUIRE(track.samples().front().timestamp_s == 4.0);
  REQUIRE(track.at(4.5)->translation().x() == Approx(4.5));
}
