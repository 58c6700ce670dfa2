#pragma once
// CANopen (CiA 301) and CiA 402 identifiers and object indices used by the master and the drive
// emulator (REFERENCES.md, "CANopen CiA 402").
#include <cstdint>

namespace ius::canopen {

// COB-IDs (function code + node id).
inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kTpdoBase[4] = {0x180, 0x280, 0x380, 0x480};
inline constexpr std::uint32_t kRpdoBase[4] = {0x200, 0x300, 0x400, 0x500};
inline constexpr std::uint32_t kSdoTxBase = 0x580;  // server -> client
inline constexpr std::uint32_t kSdoRxBase = 0x600;  // client -> server
inline constexpr std::uint32_t kHeartbeatBase = 0x700;
inline constexpr std::uint32_t kPdoDisabledBit = 0x80000000u;  // COB-ID bit 31: PDO not valid
inline constexpr std::uint32_t kPdoNoRtrBit = 0x40000000u;     // COB-ID bit 30: no RTR allowed

// NMT commands (byte 0 of the NMT frame; byte 1 is the node id, 0 = all).
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

// Heartbeat / NMT states.
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
  kUnknown = 0xFF,
};

// Object dictionary indices.
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kProducerHeartbeat = 0x1017;
// Identity (CiA 301, mandatory): sub 1 vendor id, 2 product code, 3 revision, 4 serial number.
inline constexpr std::uint16_t kIdentity = 0x1018;
inline constexpr std::uint8_t kIdentityVendorId = 1;
inline constexpr std::uint8_t kIdentityProductCode = 2;
inline constexpr std::uint8_t kIdentityRevision = 3;
inline constexpr std::uint8_t kIdentitySerial = 4;
inline constexpr std::uint16_t kRpdoComm = 0x1400;
inline constexpr std::uint16_t kRpdoMap = 0x1600;
inline constexpr std::uint16_t kTpdoComm = 0x1800;
inline constexpr std::uint16_t kTpdoMap = 0x1A00;
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kModesOfOperation = 0x6060;
inline constexpr std::uint16_t kModesDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;
inline constexpr std::uint16_t kVelocityActual = 0x606C;
inline constexpr std::uint16_t kTargetTorque = 0x6071;
inline constexpr std::uint16_t kMaxTorque = 0x6072;
inline constexpr std::uint16_t kRatedTorque = 0x6076;
inline constexpr std::uint16_t kTorqueActual = 0x6077;

inline constexpr std::int8_t kModeCst = 10;
inline constexpr std::int8_t kModeCsv = 9;
inline constexpr std::int8_t kModeCsp = 8;

// Statusword bit 12 in the cyclic synchronous modes (CiA 402): 1 = the drive follows the target
// (CST: target torque 0x6071), 0 = it ignores it.
inline constexpr std::uint16_t kStatusTargetFollowed = 0x1000;

// EMCY error codes (CiA 301 table 21, CiA 402) used here, and the error register 0x1001 bits.
namespace emcy {
inline constexpr std::uint16_t kErrorReset = 0x0000;  // "error reset or no error"
inline constexpr std::uint16_t kContinuousOvercurrent = 0x2310;
inline constexpr std::uint16_t kCommunication = 0x8100;   // generic (CANopenNode: SYNC timeout)
inline constexpr std::uint16_t kHeartbeatError = 0x8130;  // life guard or heartbeat error
inline constexpr std::uint8_t kRegGeneric = 0x01;
inline constexpr std::uint8_t kRegCurrent = 0x02;
inline constexpr std::uint8_t kRegVoltage = 0x04;
inline constexpr std::uint8_t kRegTemperature = 0x08;
inline constexpr std::uint8_t kRegCommunication = 0x10;
inline constexpr std::uint8_t kRegDeviceProfile = 0x20;
inline constexpr std::uint8_t kRegManufacturer = 0x80;
// The error register for an active error `code`: the generic bit and the class of the code's
// first hex digit (2 current, 3 voltage, 4 temperature, 8 communication, F manufacturer).
constexpr std::uint8_t errorRegisterFor(std::uint16_t code) {
  if (code == kErrorReset) return 0;
  std::uint8_t reg = kRegGeneric;
  switch (code >> 12) {
    case 0x2:
      reg |= kRegCurrent;
      break;
    case 0x3:
      reg |= kRegVoltage;
      break;
    case 0x4:
      reg |= kRegTemperature;
      break;
    case 0x8:
      reg |= kRegCommunication;
      break;
    case 0xF:
      reg |= kRegManufacturer;
      break;
    default:
      break;
  }
  return reg;
}
}  // namespace emcy

// A PDO mapping entry: index << 16 | subindex << 8 | bit length.
constexpr std::uint32_t mapEntry(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) {
  return (static_cast<std::uint32_t>(index) << 16) | (static_cast<std::uint32_t>(sub) << 8) | bits;
}

// SDO abort codes (CiA 301 table 22) used here.
namespace abort {
inline constexpr std::uint32_t kTimeout = 0x05040000;
inline constexpr std::uint32_t kBadCommand = 0x05040001;
inline constexpr std::uint32_t kUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kWriteOnly = 0x06010001;
inline constexpr std::uint32_t kReadOnly = 0x06010002;
inline constexpr std::uint32_t kNoObject = 0x06020000;
inline constexpr std::uint32_t kNotMappable = 0x06040041;
inline constexpr std::uint32_t kPdoTooLong = 0x06040042;
inline constexpr std::uint32_t kLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kNoSubindex = 0x06090011;
inline constexpr std::uint32_t kValueRange = 0x06090030;
inline constexpr std::uint32_t kGeneral = 0x08000000;
inline constexpr std::uint32_t kDeviceState = 0x08000022;
}  // namespace abort

const char* abortCodeText(std::uint32_t code);

}  // namespace ius::canopen
