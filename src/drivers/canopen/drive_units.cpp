#include "drivers/canopen/drive_units.hpp"

#include <cmath>
#include <numbers>

namespace ius::canopen {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

double DriveUnits::positionRad(std::int32_t counts) const {
  return direction * (counts / encoder_counts_per_rev) * kTwoPi / gear_ratio;
}

double DriveUnits::velocityRadPerS(std::int32_t counts_per_s) const {
  return direction * (counts_per_s / encoder_counts_per_rev) * kTwoPi / gear_ratio;
}

double DriveUnits::torqueNm(std::int16_t permille) const {
  return direction * (permille / 1000.0) * (rated_torque_mnm / 1000.0) * gear_ratio;
}

std::int16_t DriveUnits::torquePermille(double joint_torque_nm, bool* clamped) const {
  const double motor_nm = direction * joint_torque_nm / gear_ratio;
  double permille = std::nearbyint(motor_nm / (rated_torque_mnm / 1000.0) * 1000.0);
  const double limit = max_torque_permille;
  bool hit = false;
  if (!(permille <= limit)) {  // also catches NaN: a NaN command becomes 0 below
    hit = true;
    permille = std::isnan(permille) ? 0.0 : limit;
  } else if (permille < -limit) {
    hit = true;
    permille = -limit;
  }
  if (clamped) *clamped = hit;
  return static_cast<std::int16_t>(permille);
}

std::int32_t DriveUnits::positionCounts(double rad) const {
  return static_cast<std::int32_t>(
      std::llround(direction * rad * gear_ratio / kTwoPi * encoder_counts_per_rev));
}

std::int32_t DriveUnits::velocityCounts(double rad_per_s) const {
  return static_cast<std::int32_t>(
      std::llround(direction * rad_per_s * gear_ratio / kTwoPi * encoder_counts_per_rev));
}

}  // namespace ius::canopen
