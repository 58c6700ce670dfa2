#pragma once
// Conversion between a drive's units and the joint's: encoder counts on the motor side, the gear
// ratio, the rated torque 0x6076 (mNm, motor side) and the per-mille torque objects 0x6071 and
// 0x6077. Velocity 0x606C is taken in encoder counts per second. Values come from the board.
#include <cstdint>

namespace ius::canopen {

struct DriveUnits {
  double gear_ratio = 1.0;                  // motor revolutions per joint revolution
  double encoder_counts_per_rev = 1.0;      // per motor revolution
  double rated_torque_mnm = 1000.0;         // motor side
  int direction = 1;                        // drive sign relative to the joint axis
  std::int16_t max_torque_permille = 3000;  // command clamp (like 0x6072)

  double positionRad(std::int32_t counts) const;
  double velocityRadPerS(std::int32_t counts_per_s) const;
  double torqueNm(std::int16_t permille) const;  // joint side
  // Joint torque (Nm) to a per-mille command, rounded to nearest and clamped to
  // +-max_torque_permille. `clamped` (optional) tells whether the clamp acted.
  std::int16_t torquePermille(double joint_torque_nm, bool* clamped = nullptr) const;
  std::int32_t positionCounts(double rad) const;
  std::int32_t velocityCounts(double rad_per_s) const;
};

}  // namespace ius::canopen
