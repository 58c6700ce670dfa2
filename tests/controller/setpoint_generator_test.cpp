#include <cmath>

#include <catch2/catch.hpp>

#include "control/controller/jerk_limited_profile.hpp"
#include "control/controller/setpoint_generator.hpp"
#include "support/alloc_counter.hpp"

using namespace ius::controller;

namespace {

struct Peaks {
  double tangent_speed = 0, tangent_accel = 0, tangent_jerk = 0;
  double normal_speed = 0, normal_accel = 0, normal_jerk = 0;
  double rotation_speed = 0;
  double worst_velocity_consistency = 0;  // |finite-difference velocity - reported velocity|
};

// Runs the generator to idle, recording peaks and checking that the reported velocity is the
// derivative of the reported position.
Peaks run(SetpointGenerator& generator, double dt, int max_steps, Setpoint& last) {
  Peaks peaks;
  Setpoint previous;
  generator.step(0.0, previous);
  for (int i = 0; i < max_steps && !generator.idle(); ++i) {
    Setpoint now;
    generator.step(dt, now);
    peaks.tangent_speed = std::max(peaks.tangent_speed, now.velocity.head<2>().norm());
    peaks.tangent_accel = std::max(peaks.tangent_accel, now.acceleration.head<2>().norm());
    peaks.tangent_jerk = std::max(peaks.tangent_jerk, now.jerk.head<2>().norm());
    peaks.normal_speed = std::max(peaks.normal_speed, std::abs(now.velocity(2)));
    peaks.normal_accel = std::max(peaks.normal_accel, std::abs(now.acceleration(2)));
    peaks.normal_jerk = std::max(peaks.normal_jerk, std::abs(now.jerk(2)));
    peaks.rotation_speed = std::max(peaks.rotation_speed, std::abs(now.velocity(3)));
    const Vector4 fd = (now.position - previous.position) / dt;
    const Vector4 mean = 0.5 * (now.velocity + previous.velocity);
    peaks.worst_velocity_consistency =
        std::max(peaks.worst_velocity_consistency, (fd - mean).cwiseAbs().maxCoeff());
    previous = now;
  }
  last = previous;
  return peaks;
}

}  // namespace

TEST_CASE("the jerk-limited profile reaches the distance within every limit") {
  const MotionLimits limits{0.01, 0.05, 0.5};
  for (double distance : {0.0, 1e-5, 1e-4, 2e-3, 0.05}) {
    JerkLimitedProfile profile;
    REQUIRE(profile.plan(distance, limits));
    double peak_v = 0, peak_a = 0, peak_j = 0;
    const int n = 2000;
    for (int i = 0; i <= n; ++i) {
      const MotionState s = profile.evaluate(profile.duration() * i / n);
      peak_v = std::max(peak_v, std::abs(s.velocity));
      peak_a = std::max(peak_a, std::abs(s.acceleration));
      peak_j = std::max(peak_j, std::abs(s.jerk));
      CHECK(s.velocity >= -1e-15);
    }
    CHECK(peak_v <= limits.velocity * (1 + 1e-9));
    CHECK(peak_a <= limits.acceleration * (1 + 1e-9));
    CHECK(peak_j <= limits.jerk * (1 + 1e-9));
    // Just before the end the position is continuous with the final one.
    const MotionState near_end = profile.evaluate(profile.duration() * (1 - 1e-9));
    CHECK(near_end.position == Approx(distance).margin(1e-12));
    CHECK(profile.evaluate(profile.duration() + 1.0).position == distance);
  }
  // Long moves cruise at the speed limit.
  JerkLimitedProfile cruise;
  REQUIRE(cruise.plan(0.05, limits));
  CHECK(cruise.evaluate(0.5 * cruise.duration()).velocity == Approx(limits.velocity));
  JerkLimitedProfile bad;
  CHECK_FALSE(bad.plan(-1.0, limits));
  CHECK_FALSE(bad.plan(1.0, MotionLimits{0.0, 1.0, 1.0}));
}

TEST_CASE("approach, depth ramp and raster respect the limits and end on their targets") {
  SetpointLimits limits;
  limits.tangent = {0.01, 0.05, 0.5};
  limits.normal = {0.005, 0.02, 0.2};
  SetpointGenerator generator(limits);
  generator.reset(Vector4(0.0, 0.0, 0.05, 0.0));
  REQUIRE(generator.pushApproach(Vector2(0.02, -0.01), 0.01) == PushResult::kOk);
  REQUIRE(generator.pushDepth(-0.004) == PushResult::kOk);
  RasterSpec raster;
  raster.start = Vector2(0.02, -0.01);
  raster.line_length_m = 0.03;
  raster.line_spacing_m = 0.004;
  raster.line_count = 3;
  raster.speed_m_s = 0.008;  // slower than the tangent limit
  REQUIRE(generator.pushRaster(raster) == PushResult::kOk);
  CHECK(generator.queued() == 3 + 1 + 6);

  Setpoint last;
  const Peaks peaks = run(generator, 0.001, 100000, last);
  REQUIRE(generator.idle());
  CHECK(peaks.tangent_speed <= 0.01 * (1 + 1e-9));
  CHECK(peaks.tangent_speed >= 0.0079);  // the raster reaches its speed
  CHECK(peaks.tangent_accel <= 0.05 * (1 + 1e-9));
  CHECK(peaks.tangent_jerk <= 0.5 * (1 + 1e-9));
  CHECK(peaks.normal_speed <= 0.005 * (1 + 1e-9));
  CHECK(peaks.normal_accel <= 0.02 * (1 + 1e-9));
  CHECK(peaks.normal_jerk <= 0.2 * (1 + 1e-9));
  CHECK(peaks.worst_velocity_consistency < 1e-6);
  // The raster ends at the far end of its third line, at the contact depth.
  const Vector4 expected(0.02 + 0.03, -0.01 + 2 * 0.004, -0.004, 0.0);
  CHECK((last.position - expected).norm() < 1e-12);
  CHECK(last.velocity.norm() == 0.0);
}

TEST_CASE("the approach never moves sideways below the start height") {
  SetpointGenerator generator(SetpointLimits{});
  generator.reset(Vector4(0.0, 0.0, 0.004, 0.0));  // starting close to the surface
  REQUIRE(generator.pushApproach(Vector2(0.03, 0.0), 0.02) == PushResult::kOk);
  Setpoint out;
  generator.step(0.0, out);
  while (!generator.idle()) {
    generator.step(0.001, out);
    if (std::abs(out.velocity(0)) > 0.0) CHECK(out.position(2) == Approx(0.02));
  }
  CHECK((out.position - Vector4(0.03, 0.0, 0.02, 0.0)).norm() < 1e-12);
}

TEST_CASE("a full buffer refuses the whole push with a reason, bad waypoints are refused") {
  SetpointGenerator generator(SetpointLimits{});
  generator.reset(Vector4::Zero());
  std::size_t accepted = 0;
  while (generator.push({Vector4(0.001 * accepted, 0, 0, 0), 0.0}) == PushResult::kOk) ++accepted;
  CHECK(accepted == SetpointGenerator::kCapacity);
  CHECK(generator.push({Vector4::Zero(), 0.0}) == PushResult::kBufferFull);
  CHECK(std::string(toString(PushResult::kBufferFull)).find("full") != std::string::npos);

  SetpointGenerator small(SetpointLimits{});
  small.reset(Vector4::Zero());
  for (std::size_t i = 0; i + 3 < SetpointGenerator::kCapacity; ++i) {
    REQUIRE(small.push({Vector4(0.001 * i, 0, 0, 0), 0.0}) == PushResult::kOk);
  }
  RasterSpec raster;
  raster.line_count = 2;  // needs 4 slots, 3 are free
  raster.line_length_m = 0.01;
  const std::size_t before = small.queued();
  CHECK(small.pushRaster(raster) == PushResult::kBufferFull);
  CHECK(small.queued() == before);
  raster.line_count = 0;
  CHECK(small.pushRaster(raster) == PushResult::kBadRaster);
  CHECK(small.push({Vector4(std::nan(""), 0, 0, 0), 0.0}) == PushResult::kNonFinite);
  CHECK(small.push({Vector4::Zero(), -1.0}) == PushResult::kBadSpeed);
  SetpointLimits bad;
  bad.normal.jerk = 0.0;
  CHECK_THROWS_WITH(SetpointGenerator(bad), Catch::Contains("normal.jerk"));
}

TEST_CASE("stepping and pushing allocate nothing") {
  SetpointGenerator generator(SetpointLimits{});
  generator.reset(Vector4::Zero());
  Setpoint out;
  const std::size_t allocations = ius::testing::countAllocations([&] {
    generator.pushApproach(Vector2(0.01, 0.01), 0.01);
    RasterSpec raster;
    raster.line_count = 4;
    raster.line_length_m = 0.01;
    raster.line_spacing_m = 0.002;
    generator.pushRaster(raster);
    for (int i = 0; i < 5000; ++i) generator.step(0.001, out);
  });
  CHECK(allocations == 0);
}
