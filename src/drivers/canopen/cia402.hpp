#pragma once
// The CiA 402 drive state machine: decoding the statusword and choosing the controlword that
// moves a drive towards a goal (the master side), plus the device-side transition on a
// controlword (used by the drive emulator). Pure functions, RT-safe.
#include <cstdint>

namespace ius::canopen {

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,
};

enum class DriveGoal : std::uint8_t { kDisabled, kOperationEnabled, kQuickStop };

namespace controlword {
inline constexpr std::uint16_t kShutdown = 0x06;
inline constexpr std::uint16_t kSwitchOn = 0x07;
inline constexpr std::uint16_t kEnableOperation = 0x0F;
inline constexpr std::uint16_t kDisableVoltage = 0x00;
inline constexpr std::uint16_t kQuickStop = 0x02;
inline constexpr std::uint16_t kFaultReset = 0x80;
}  // namespace controlword

DriveState decodeStatusword(std::uint16_t statusword);
// The statusword a device in `state` reports (bit 4 voltage enabled, bit 9 remote as a drive
// would).
std::uint16_t statuswordFor(DriveState state);
const char* driveStateName(DriveState state);

// Master side: the next controlword for a drive in `state` heading for `goal`. A fault is reset
// only when `fault_reset` is asked for, as a rising edge of bit 7 (so `last_controlword` matters).
std::uint16_t nextControlword(DriveState state, DriveGoal goal, bool fault_reset,
                              std::uint16_t last_controlword);

// Device side: the state after receiving `controlword` in `state` (faults are raised elsewhere).
// `previous_controlword` detects the fault-reset rising edge.
DriveState applyControlword(DriveState state, std::uint16_t controlword,
                            std::uint16_t previous_controlword);

}  // namespace ius::canopen
