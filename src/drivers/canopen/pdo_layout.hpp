#pragma once
// The fixed PDO mappings the master configures on every drive (all synchronous, every SYNC):
//   RPDO1 (0x200+n): controlword 0x6040 u16, target torque 0x6071 i16                  4 bytes
//   classical CAN bus:
//     TPDO1 (0x180+n): statusword 0x6041 u16, position 0x6064 i32, torque 0x6077 i16     8 bytes
//     TPDO2 (0x280+n): velocity 0x606C i32                                               4 bytes
//   CAN FD bus (PDOs sent as FD frames with bit-rate switch):
//     TPDO1 (0x180+n): statusword, position, velocity 0x606C i32, torque                12 bytes
//     TPDO2 disabled.
// The same table drives the configuration SDOs, the packing and the bus schedule.
#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace ius::canopen {

struct PdoLayout {
  bool fd = false;
  std::uint8_t rpdo1_bytes = 4;
  std::uint8_t tpdo1_bytes = 8;
  std::uint8_t tpdo2_bytes = 4;  // 0 when disabled
};
PdoLayout pdoLayout(bool fd);

// One configuration write: object, subindex, value, size in bytes.
struct SdoWrite {
  std::uint16_t index;
  std::uint8_t sub;
  std::uint32_t value;
  std::uint8_t size;
};
inline constexpr int kMaxConfigWrites = 32;
struct ConfigSequence {
  SdoWrite writes[kMaxConfigWrites];
  int count = 0;
};
// The SDO downloads that install the layout, select CST and set the heartbeat producer time.
ConfigSequence configurationWrites(std::uint8_t node, bool fd, std::uint16_t heartbeat_ms);

struct DriveCommand {
  std::uint16_t controlword = 0;
  std::int16_t target_torque = 0;  // per-mille of rated torque
};
struct DriveSample {
  std::uint16_t statusword = 0;
  std::int32_t position = 0;  // counts
  std::int32_t velocity = 0;  // counts/s
  std::int16_t torque = 0;    // per-mille of rated torque
};

can::Frame packRpdo1(std::uint8_t node, const DriveCommand& command, bool fd);
// Decode into `sample`; false (sample untouched) when the frame's length does not match.
bool unpackTpdo1(const can::Frame& frame, bool fd, DriveSample& sample);
bool unpackTpdo2(const can::Frame& frame, DriveSample& sample);

}  // namespace ius::canopen
