#include "drivers/canopen/cia402.hpp"

#include "drivers/canopen/canopen_ids.hpp"

namespace ius::canopen {

DriveState decodeStatusword(std::uint16_t sw) {
  switch (sw & 0x4F) {
    case 0x00:
      return DriveState::kNotReadyToSwitchOn;
    case 0x40:
      return DriveState::kSwitchOnDisabled;
    case 0x0F:
      return DriveState::kFaultReactionActive;
    case 0x08:
      return DriveState::kFault;
    default:
      break;
  }
  switch (sw & 0x6F) {
    case 0x21:
      return DriveState::kReadyToSwitchOn;
    case 0x23:
      return DriveState::kSwitchedOn;
    case 0x27:
      return DriveState::kOperationEnabled;
    case 0x07:
      return DriveState::kQuickStopActive;
    default:
      return DriveState::kUnknown;
  }
}

std::uint16_t statuswordFor(DriveState state) {
  constexpr std::uint16_t kRemote = 0x0200, kVoltage = 0x0010;
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return kRemote;
    case DriveState::kSwitchOnDisabled:
      return 0x40 | kRemote;
    case DriveState::kReadyToSwitchOn:
      return 0x21 | kVoltage | kRemote;
    case DriveState::kSwitchedOn:
      return 0x23 | kVoltage | kRemote;
    case DriveState::kOperationEnabled:
      return 0x27 | kVoltage | kRemote;
    case DriveState::kQuickStopActive:
      return 0x07 | kVoltage | kRemote;
    case DriveState::kFaultReactionActive:
      return 0x0F | kVoltage | kRemote;
    case DriveState::kFault:
      return 0x08 | kRemote;
    default:
      return 0;
  }
}

const char* driveStateName(DriveState state) {
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case DriveState::kSwitchOnDisabled:
      return "switch on disabled";
    case DriveState::kReadyToSwitchOn:
      return "ready to switch on";
    case DriveState::kSwitchedOn:
      return "switched on";
    case DriveState::kOperationEnabled:
      return "operation enabled";
    case DriveState::kQuickStopActive:
      return "quick stop active";
    case DriveState::kFaultReactionActive:
      return "fault reaction active";
    case DriveState::kFault:
      return "fault";
    default:
      return "unknown";
  }
}

std::uint16_t nextControlword(DriveState state, DriveGoal goal, bool fault_reset,
                              std::uint16_t last) {
  using namespace controlword;
  switch (state) {
    case DriveState::kFault:
      if (!fault_reset) return kDisableVoltage;
      // Rising edge: bit 7 low for one cycle, then high.
      return (last & kFaultReset) ? kDisableVoltage : kFaultReset;
    case DriveState::kFaultReactionActive:
    case DriveState::kNotReadyToSwitchOn:
    case DriveState::kUnknown:
      return kDisableVoltage;
    default:
      break;
  }
  if (goal == DriveGoal::kDisabled) return kDisableVoltage;
  if (goal == DriveGoal::kQuickStop) {
    // Quick stop only means something from operation enabled; elsewhere power stays off.
    if (state == DriveState::kOperationEnabled || state == DriveState::kQuickStopActive)
      return kQuickStop;
    return kDisableVoltage;
  }
  switch (state) {
    case DriveState::kSwitchOnDisabled:
      return kShutdown;
    case DriveState::kReadyToSwitchOn:
      return kSwitchOn;
    case DriveState::kSwitchedOn:
    case DriveState::kOperationEnabled:
    case DriveState::kQuickStopActive:
      return kEnableOperation;
    default:
      return kDisableVoltage;
  }
}

DriveState applyControlword(DriveState state, std::uint16_t cw, std::uint16_t previous) {
  const bool fault_reset_edge = (cw & 0x80) && !(previous & 0x80);
  const bool disable_voltage = (cw & 0x02) == 0;
  const bool quick_stop = (cw & 0x06) == 0x02;  // enable voltage set, quick stop bit low
  const bool shutdown = (cw & 0x87) == 0x06;
  const bool switch_on = (cw & 0x8F) == 0x07;
  const bool enable_operation = (cw & 0x8F) == 0x0F;
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return DriveState::kSwitchOnDisabled;  // self-test done
    case DriveState::kSwitchOnDisabled:
      return shutdown ? DriveState::kReadyToSwitchOn : state;
    case DriveState::kReadyToSwitchOn:
      if (disable_voltage || quick_stop) return DriveState::kSwitchOnDisabled;
      if (switch_on) return DriveState::kSwitchedOn;
      if (enable_operation) return DriveState::kOperationEnabled;  // transitions 3 and 4 at once
      return state;
    case DriveState::kSwitchedOn:
      if (disable_voltage || quick_stop) return DriveState::kSwitchOnDisabled;
      if (shutdown) return DriveState::kReadyToSwitchOn;
      if (enable_operation) return DriveState::kOperationEnabled;
      return state;
    case DriveState::kOperationEnabled:
      if (disable_voltage) return DriveState::kSwitchOnDisabled;
      if (quick_stop) return DriveState::kQuickStopActive;
      if (shutdown) return DriveState::kReadyToSwitchOn;
      if (switch_on) return DriveState::kSwitchedOn;
      return state;
    case DriveState::kQuickStopActive:
      if (disable_voltage) return DriveState::kSwitchOnDisabled;
      if (enable_operation) return DriveState::kOperationEnabled;  // transition 16
      return state;
    case DriveState::kFaultReactionActive:
      return DriveState::kFault;
    case DriveState::kFault:
      return fault_reset_edge ? DriveState::kSwitchOnDisabled : state;
    default:
      return state;
  }
}

const char* abortCodeText(std::uint32_t code) {
  switch (code) {
    case abort::kTimeout:
      return "SDO protocol timed out";
    case abort::kBadCommand:
      return "command specifier not valid or unknown";
    case abort::kUnsupportedAccess:
      return "unsupported access to an object";
    case abort::kWriteOnly:
      return "attempt to read a write only object";
    case abort::kReadOnly:
      return "attempt to write a read only object";
    case abort::kNoObject:
      return "object does not exist in the object dictionary";
    case abort::kNotMappable:
      return "object cannot be mapped to the PDO";
    case abort::kPdoTooLong:
      return "number and length of mapped objects exceed PDO length";
    case abort::kLengthMismatch:
      return "data type does not match, length of service parameter does not match";
    case abort::kNoSubindex:
      return "sub-index does not exist";
    case abort::kValueRange:
      return "invalid value for parameter";
    case abort::kGeneral:
      return "general error";
    case abort::kDeviceState:
      return "data cannot be transferred because of the present device state";
    default:
      return "unknown abort code";
  }
}

}  // namespace ius::canopen
