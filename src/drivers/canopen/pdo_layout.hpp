#pragma once
// The fixed PDO layout the master configures on every drive: classic CiA 301 on every bus
// (PDOs of at most 8 bytes, classical frames), all synchronous (transmission type 1, every SYNC):
//   RPDO1 (0x200+n): controlword 0x6040 u16, target torque 0x6071 i16                  4 bytes
//   TPDO1 (0x180+n): statusword 0x6041 u16, position 0x6064 i32, torque 0x6077 i16     8 bytes
//   TPDO2 (0x280+n): velocity 0x606C i32                                               4 bytes
// The 96 bits of feedback do not fit one classic PDO, so they are split over TPDO1 and TPDO2.
// TPDO COB-IDs carry bit 30 ("no RTR allowed"): the drives answer no remote requests.
// There is no CAN FD layout: CANopen FD (CiA 1301) replaces SDO by USDO and changes EMCY, and
// few CiA 402 drives speak it; a bus mixing FD PDOs with classic services matches neither
// standard (issue 16).
// The same table drives the configuration SDOs, the packing and the bus schedule.
#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace ius::canopen {

inline constexpr std::uint8_t kRpdo1Bytes = 4;
inline constexpr std::uint8_t kTpdo1Bytes = 8;
inline constexpr std::uint8_t kTpdo2Bytes = 4;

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
ConfigSequence configurationWrites(std::uint8_t node, std::uint16_t heartbeat_ms);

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

can::Frame packRpdo1(std::uint8_t node, const DriveCommand& command);
// Decode into `sample`; false (sample untouched) when the frame's length or kind does not match
// (an FD frame is not a classic PDO).
bool unpackTpdo1(const can::Frame& frame, DriveSample& sample);
bool unpackTpdo2(const can::Frame& frame, DriveSample& sample);

}  // namespace ius::canopen
