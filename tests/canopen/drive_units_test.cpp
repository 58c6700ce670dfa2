// Unit conversion from drive units to joint units, against hand-worked values.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "drivers/canopen/drive_units.hpp"

using namespace ius::canopen;

namespace {
DriveUnits pandaJoint1() {
  DriveUnits u;  // boards/sim: gear 100, 16384 counts/rev, 870 mNm rated
  u.gear_ratio = 100;
  u.encoder_counts_per_rev = 16384;
  u.rated_torque_mnm = 870;
  return u;
}
}  // namespace

TEST_CASE("position, velocity and torque convert with gear, counts and rated torque",
          "[canopen][units]") {
  DriveUnits u = pandaJoint1();
  // A quarter of a joint turn is 25 motor turns: 409600 counts.
  CHECK(u.positionRad(409600) == Approx(std::numbers::pi / 2));
  // One joint turn per second = 100 motor turns per second = 1638400 counts/s.
  CHECK(u.velocityRadPerS(1638400) == Approx(2 * std::numbers::pi));
  // 500 per-mille of 0.87 Nm at the motor, times 100 at the joint: 43.5 Nm.
  CHECK(u.torqueNm(500) == Approx(43.5));
  CHECK(u.torqueNm(-1000) == Approx(-87.0));
  // 10 Nm at the joint: 0.1 Nm at the motor = 114.9 per-mille -> 115.
  CHECK(u.torquePermille(10.0) == 115);
  u.direction = -1;
  CHECK(u.positionRad(409600) == Approx(-std::numbers::pi / 2));
  CHECK(u.torqueNm(500) == Approx(-43.5));
  CHECK(u.torquePermille(10.0) == -115);
}

TEST_CASE("torque commands clamp to the limit and reject NaN", "[canopen][units]") {
  DriveUnits u = pandaJoint1();
  u.max_torque_permille = 1000;
  bool clamped = false;
  CHECK(u.torquePermille(200.0, &clamped) == 1000);
  CHECK(clamped);
  CHECK(u.torquePermille(-200.0, &clamped) == -1000);
  CHECK(clamped);
  CHECK(u.torquePermille(std::nan(""), &clamped) == 0);
  CHECK(clamped);
  CHECK(u.torquePermille(43.5, &clamped) == 500);
  CHECK_FALSE(clamped);
}

TEST_CASE("conversions round-trip within one count", "[canopen][units]") {
  DriveUnits u = pandaJoint1();
  u.direction = -1;
  for (double q = -2.9; q <= 2.9; q += 0.173) {
    const std::int32_t counts = u.positionCounts(q);
    CHECK(std::fabs(u.positionRad(counts) - q) <= 2 * std::numbers::pi / (16384.0 * 100.0));
    CHECK(u.velocityRadPerS(u.velocityCounts(q)) == Approx(q).margin(1e-5));
  }
}
