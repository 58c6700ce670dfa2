// Issue 16 in the in-process lockstep rig: ius-control's CAN I/O and control core against the
// bus simulator's CiA 402 drive emulators and the plant, on one clock.
//   item 2  a drive in Operation Enabled that ignores its target (statusword bit 12 = 0) leaves
//           the loop open: a reset is not acknowledged, and in hold it is a drive_disabled stop;
//   item 6  after the category-1 stop the nodes are put into NMT Pre-operational.
#include <catch2/catch.hpp>

#include "bus_rig.hpp"

using namespace ius;
using integration::BusRig;
using integration::BusRigOptions;
using runtime::Refusal;

namespace {

board::Board simBoard() {
  board::Board board = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  board.plant->tissue.samples_length = 10;
  board.plant->tissue.samples_width = 3;
  return board;
}

runtime::Command command(runtime::CommandType type) {
  runtime::Command c;
  c.type = type;
  return c;
}

}  // namespace

TEST_CASE("rig: a drive that ignores its target is no closed loop", "[operator_safety][issue16]") {
  BusRig rig(simBoard(), BusRigOptions{});
  SECTION("in hold: drive_disabled, category-1 stop, brakes") {
    REQUIRE(rig.startup());
    REQUIRE(rig.command(command(runtime::CommandType::kHold)).refusal == Refusal::kNone);
    rig.runFor(0.3);
    rig.sim().drive(6).setTargetIgnored(true);  // joint 7: still "Operation Enabled"
    rig.runFor(0.01);
    CHECK(rig.sim().drive(6).driveState() == canopen::DriveState::kOperationEnabled);
    CHECK_FALSE(rig.io().drivesEnabled());
    rig.runFor(0.6);
    const auto& safety = rig.core().safetyData();
    CHECK(safety.state >= safety::SafetyState::kStop1);
    CHECK(safety.cause == safety::Watch::kDriveDisabled);
    REQUIRE(safety.log.size() >= 2);  // the reset, then the drive that left the loop
    CHECK_FALSE(rig.output().torque_enabled);
    CHECK(rig.sim().plant().brakesEngaged());
    CHECK(rig.io().lastEvent().event == canopen::MasterEvent::kTargetIgnored);
  }
  SECTION("at reset: not acknowledged while a drive ignores its target") {
    REQUIRE(rig.startup(3000, false));
    rig.sim().drive(5).setTargetIgnored(true);
    const auto reset = rig.command(command(runtime::CommandType::kReset));
    INFO(runtime::describeCommandResult(reset));
    CHECK(reset.refusal != Refusal::kNone);
    CHECK_FALSE(rig.io().drivesEnabled());
    CHECK_FALSE(rig.output().torque_enabled);
  }
}

TEST_CASE("rig: after the category-1 stop every node goes to NMT pre-operational",
          "[operator_safety][issue16]") {
  BusRig rig(simBoard(), BusRigOptions{});
  REQUIRE(rig.startup());
  REQUIRE(rig.command(command(runtime::CommandType::kHold)).refusal == Refusal::kNone);
  rig.runFor(0.3);
  REQUIRE(rig.command(command(runtime::CommandType::kStop)).refusal == Refusal::kNone);
  rig.runFor(rig.board().limits.stop1_duration_s + 0.1);
  REQUIRE_FALSE(rig.output().torque_enabled);
  REQUIRE(rig.sim().plant().brakesEngaged());
  const std::uint64_t events_before = rig.io().masterEvents();
  // ius-control's shutdown after its loop: NMT Enter Pre-operational, SYNC until confirmed.
  const auto period = static_cast<std::int64_t>(1e9 / rig.board().control.rate_hz);
  int cycles = 0;
  bool confirmed = false;
  while (!confirmed && cycles < 100) {
    confirmed = rig.io().shutdownCycle();
    rig.sim().advance(period);
    ++cycles;
  }
  CHECK(confirmed);
  CHECK(cycles <= 25);  // two heartbeat periods and a little
  for (int i = 0; i < rig.sim().driveCount(); ++i) {
    INFO("drive " << i);
    CHECK(rig.sim().drive(i).nmtState() == canopen::NmtState::kPreOperational);
    CHECK(rig.sim().drive(i).brakeEngaged());
  }
  CHECK(rig.io().masterEvents() == events_before);  // the commanded state is no event
  CHECK(rig.sim().plant().brakesEngaged());
}
