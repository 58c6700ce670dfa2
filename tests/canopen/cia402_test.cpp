// CiA 402 state machine: statusword decoding, the master's controlword choice and the device's
// transitions, composed so each path is walked as a drive would.
#include <catch2/catch.hpp>

#include "drivers/canopen/cia402.hpp"

using namespace ius::canopen;

namespace {
constexpr DriveState kAll[] = {DriveState::kNotReadyToSwitchOn,  DriveState::kSwitchOnDisabled,
                               DriveState::kReadyToSwitchOn,     DriveState::kSwitchedOn,
                               DriveState::kOperationEnabled,    DriveState::kQuickStopActive,
                               DriveState::kFaultReactionActive, DriveState::kFault};

// Master and device in a loop: returns the states visited until `goal_state` (or 10 steps).
std::vector<DriveState> walk(DriveState start, DriveGoal goal, bool reset, DriveState goal_state) {
  std::vector<DriveState> path{start};
  DriveState s = start;
  std::uint16_t cw = 0, previous = 0;
  for (int i = 0; i < 10 && s != goal_state; ++i) {
    cw = nextControlword(s, goal, reset, cw);
    s = applyControlword(s, cw, previous);
    previous = cw;
    if (path.back() != s) path.push_back(s);
  }
  return path;
}
}  // namespace

TEST_CASE("statuswords decode to their states, ignoring unrelated bits", "[canopen][cia402]") {
  for (DriveState s : kAll) {
    INFO(driveStateName(s));
    CHECK(decodeStatusword(statuswordFor(s)) == s);
    // Vendor bits (target reached, internal limit, manufacturer) do not change the state.
    CHECK(decodeStatusword(static_cast<std::uint16_t>(statuswordFor(s) | 0xC400)) == s);
  }
  // REFERENCES patterns.
  CHECK(decodeStatusword(0x0040) == DriveState::kSwitchOnDisabled);
  CHECK(decodeStatusword(0x0021) == DriveState::kReadyToSwitchOn);
  CHECK(decodeStatusword(0x0023) == DriveState::kSwitchedOn);
  CHECK(decodeStatusword(0x0027) == DriveState::kOperationEnabled);
  CHECK(decodeStatusword(0x0007) == DriveState::kQuickStopActive);
  CHECK(decodeStatusword(0x0008) == DriveState::kFault);
}

TEST_CASE("the enable path uses shutdown, switch on, enable operation", "[canopen][cia402]") {
  CHECK(nextControlword(DriveState::kSwitchOnDisabled, DriveGoal::kOperationEnabled, false, 0) ==
        0x06);
  CHECK(nextControlword(DriveState::kReadyToSwitchOn, DriveGoal::kOperationEnabled, false, 0x06) ==
        0x07);
  CHECK(nextControlword(DriveState::kSwitchedOn, DriveGoal::kOperationEnabled, false, 0x07) ==
        0x0F);
  CHECK(walk(DriveState::kSwitchOnDisabled, DriveGoal::kOperationEnabled, false,
             DriveState::kOperationEnabled) ==
        std::vector<DriveState>{DriveState::kSwitchOnDisabled, DriveState::kReadyToSwitchOn,
                                DriveState::kSwitchedOn, DriveState::kOperationEnabled});
}

TEST_CASE("quick stop, then re-enable from quick stop active", "[canopen][cia402]") {
  CHECK(walk(DriveState::kOperationEnabled, DriveGoal::kQuickStop, false,
             DriveState::kQuickStopActive) ==
        std::vector<DriveState>{DriveState::kOperationEnabled, DriveState::kQuickStopActive});
  // Quick stop active stays while asked (no drift back to enabled).
  CHECK(applyControlword(DriveState::kQuickStopActive, 0x02, 0x02) == DriveState::kQuickStopActive);
  CHECK(walk(DriveState::kQuickStopActive, DriveGoal::kOperationEnabled, false,
             DriveState::kOperationEnabled) ==
        std::vector<DriveState>{DriveState::kQuickStopActive, DriveState::kOperationEnabled});
  // Disabling from quick stop removes power.
  CHECK(
      walk(DriveState::kQuickStopActive, DriveGoal::kDisabled, false, DriveState::kSwitchOnDisabled)
          .back() == DriveState::kSwitchOnDisabled);
}

TEST_CASE("a fault stays until a fault reset rising edge, then the drive re-enables",
          "[canopen][cia402]") {
  // Without a reset request the master keeps the drive in fault with the voltage off.
  CHECK(walk(DriveState::kFault, DriveGoal::kOperationEnabled, false,
             DriveState::kOperationEnabled) == std::vector<DriveState>{DriveState::kFault});
  // A held bit 7 is not an edge.
  CHECK(applyControlword(DriveState::kFault, 0x80, 0x80) == DriveState::kFault);
  CHECK(applyControlword(DriveState::kFault, 0x80, 0x00) == DriveState::kSwitchOnDisabled);
  // With reset: fault -> switch on disabled -> ... -> operation enabled.
  CHECK(
      walk(DriveState::kFault, DriveGoal::kOperationEnabled, true, DriveState::kOperationEnabled) ==
      std::vector<DriveState>{DriveState::kFault, DriveState::kSwitchOnDisabled,
                              DriveState::kReadyToSwitchOn, DriveState::kSwitchedOn,
                              DriveState::kOperationEnabled});
  // Fault reaction always completes into fault.
  CHECK(applyControlword(DriveState::kFaultReactionActive, 0x0F, 0x0F) == DriveState::kFault);
}

TEST_CASE("disable voltage from any powered state reaches switch on disabled",
          "[canopen][cia402]") {
  for (DriveState s : {DriveState::kReadyToSwitchOn, DriveState::kSwitchedOn,
                       DriveState::kOperationEnabled, DriveState::kQuickStopActive}) {
    INFO(driveStateName(s));
    CHECK(nextControlword(s, DriveGoal::kDisabled, false, 0x0F) == controlword::kDisableVoltage);
    CHECK(applyControlword(s, controlword::kDisableVoltage, 0x0F) == DriveState::kSwitchOnDisabled);
  }
  // Quick stop asked of a drive that is not enabled keeps it unpowered.
  CHECK(nextControlword(DriveState::kSwitchedOn, DriveGoal::kQuickStop, false, 0x07) ==
        controlword::kDisableVoltage);
}
