// Issue 10 items 2, 6 and 13 in the in-process lockstep rig: ius-control's CAN I/O and control
// core against the bus simulator's CiA 402 drive and F/T emulators and the plant, on one clock.
//   item 2  after a stop the drives stayed disabled for good while reset answered ok;
//   item 6  a stale F/T reading switched force monitoring off;
//   item 13 a restarted controller tared in contact and reported normal with drives disabled.
#include <catch2/catch.hpp>

#include <cstdio>

#include "bus_rig.hpp"
#include "support/alloc_counter.hpp"

using namespace ius;
using integration::BusRig;
using integration::BusRigOptions;
using runtime::Refusal;

namespace {

board::Board simBoard() {
  board::Board board = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  board.plant->tissue.samples_length = 10;  // fast under ASan, same stiffness per area
  board.plant->tissue.samples_width = 3;
  return board;
}

runtime::Command command(runtime::CommandType type, double distance_m = 0.0) {
  runtime::Command c;
  c.type = type;
  c.distance_m = distance_m;
  return c;
}

// Startup, hold, contact 4 mm into the dome for 3 s: the probe is in the tissue.
void holdThenContact(BusRig& rig) {
  REQUIRE(rig.startup());
  REQUIRE(rig.command(command(runtime::CommandType::kHold)).refusal == Refusal::kNone);
  rig.runFor(0.5);
  const auto contact = rig.command(command(runtime::CommandType::kContact, -0.004));
  INFO(runtime::describeCommandResult(contact));
  REQUIRE(contact.refusal == Refusal::kNone);
  rig.runFor(3.0);
  REQUIRE(rig.sim().plant().state().contact.force.norm() > 0.3);
}

}  // namespace

TEST_CASE("rig: a drive fault stops the arm, and reset clears it through CiA 402",
          "[operator_safety]") {
  BusRig rig(simBoard(), BusRigOptions{});
  REQUIRE(rig.startup());
  REQUIRE(rig.command(command(runtime::CommandType::kHold)).refusal == Refusal::kNone);
  rig.runFor(0.5);
  rig.sim().drive(2).raiseFault(0x2310);  // joint 3: overcurrent
  rig.runFor(0.6);
  const auto& safety = rig.core().safetyData();
  CHECK(safety.state == safety::SafetyState::kStop1);
  CHECK(safety.cause == safety::Watch::kDriveDisabled);
  CHECK_FALSE(rig.output().torque_enabled);
  CHECK(rig.sim().plant().brakesEngaged());
  // Motion is refused while latched, with the reason.
  const auto refused = rig.command(command(runtime::CommandType::kHold));
  CHECK(refused.refusal == Refusal::kSafetyLatched);
  // Reset: fault reset, shutdown, switch on, enable operation; answered once enabled.
  const auto reset = rig.command(command(runtime::CommandType::kReset));
  INFO(runtime::describeCommandResult(reset));
  CHECK(reset.refusal == Refusal::kNone);
  CHECK(rig.sim().allEnabled());
  CHECK(rig.io().drivesEnabled());
  CHECK(rig.output().torque_enabled);
  CHECK(rig.core().safetyData().state == safety::SafetyState::kNormal);
  // And the torque is applied again: the arm is held where the brakes held it.
  rig.runFor(1.0);
  CHECK_FALSE(rig.sim().plant().brakesEngaged());
  CHECK(rig.holdError() < 0.005);
  CHECK(rig.sim().plant().state().qdot_true.cwiseAbs().maxCoeff() < 0.01);
}

TEST_CASE("rig: reset is refused with the reason when a drive does not report",
          "[operator_safety]") {
  BusRig rig(simBoard(), BusRigOptions{});
  REQUIRE(rig.startup());
  rig.runFor(0.2);
  rig.sim().drive(4).setSilent(true);
  rig.runFor(0.5);
  CHECK(rig.core().safetyData().state != safety::SafetyState::kNormal);
  const auto reset = rig.command(command(runtime::CommandType::kReset));
  INFO(runtime::describeCommandResult(reset));
  CHECK(reset.refusal != Refusal::kNone);
  CHECK(rig.core().safetyData().state != safety::SafetyState::kNormal);
  CHECK_FALSE(rig.output().torque_enabled);
}

TEST_CASE("rig: a silent F/T sensor in contact is an F/T-age stop", "[operator_safety]") {
  BusRig rig(simBoard(), BusRigOptions{});
  holdThenContact(rig);
  REQUIRE(rig.sim().ft() != nullptr);
  rig.sim().ft()->setSilent(true);
  rig.runFor(0.1);
  const auto& safety = rig.core().safetyData();
  CHECK(safety.state == safety::SafetyState::kStop1);
  CHECK(safety.cause == safety::Watch::kFtAge);
}

TEST_CASE("rig: a restarted controller in contact stays latched and does not tare in contact",
          "[operator_safety]") {
  BusRig rig(simBoard(), BusRigOptions{});
  holdThenContact(rig);
  const double true_force = rig.sim().plant().state().contact.force.norm();
  CHECK(rig.core().tare() == core::TareState::kVerified);
  const ft::Wrench verified_tare = rig.io().ftDriver()->tareOffset();

  for (const bool stored : {false, true}) {
    INFO((stored ? "with the stored tare" : "without a stored tare"));
    // kill -9: the control side is gone; the drives see no SYNC and brake on their own.
    for (int i = 0; i < 200; ++i) rig.sim().advance(1000000);
    CHECK(rig.sim().plant().brakesEngaged());
    rig.restartControl();
    if (stored) {
      rig.io().setFtTareOffset(verified_tare);
      rig.core().useStoredTare();
    }
    REQUIRE(rig.startup(3000, /*reset=*/false));
    // Latched: drives disabled, no torque, nothing moves, motion refused.
    const model::JointVector q0 = rig.sim().plant().state().q_true;
    rig.runFor(0.5);
    CHECK(rig.core().restarted());
    CHECK_FALSE(rig.io().drivesEnabled());
    CHECK_FALSE(rig.output().torque_enabled);
    CHECK((rig.sim().plant().state().q_true - q0).cwiseAbs().maxCoeff() < 1e-6);
    CHECK(rig.command(command(runtime::CommandType::kHold)).refusal == Refusal::kRestarted);
    CHECK(rig.command(command(runtime::CommandType::kContact, -0.004)).refusal ==
          Refusal::kRestarted);
    // The operator's reset brings the drives up where the brakes hold the arm.
    REQUIRE(rig.command(command(runtime::CommandType::kReset)).refusal == Refusal::kNone);
    rig.runFor(0.5);
    CHECK(rig.io().drivesEnabled());
    // The probe is in the tissue: no tare is verified here, so surface commands wait for one.
    CHECK(rig.core().tare() != core::TareState::kVerified);
    CHECK(rig.command(command(runtime::CommandType::kContact, -0.004)).refusal ==
          Refusal::kNotTared);
    const double force_read = rig.normalForce();
    std::printf("restart in contact (%s): tare %s, force read %.3f N, true %.3f N\n",
                stored ? "stored tare" : "no stored tare", core::toString(rig.core().tare()),
                force_read, rig.sim().plant().state().contact.force.norm());
    if (stored) {
      // The stored tare, taken out of contact, reads the contact force as it is.
      CHECK(rig.core().tare() == core::TareState::kStored);
      CHECK(force_read == Approx(rig.sim().plant().state().contact.force.norm()).margin(0.1));
    } else {
      CHECK(rig.core().tare() == core::TareState::kProvisional);
    }
    CHECK(rig.core().safetyData().state == safety::SafetyState::kNormal);
  }
  CHECK(true_force > 0.3);
}

TEST_CASE("rig: applying operator commands allocates nothing (the RT thread does it)",
          "[operator_safety]") {
  BusRig rig(simBoard(), BusRigOptions{});
  REQUIRE(rig.startup());
  rig.runFor(0.2);
  runtime::Command move;
  move.type = runtime::CommandType::kMoveJoints;
  for (int i = 0; i < 7; ++i) move.joints_rad[i] = rig.state().q[i];
  move.joints_rad[0] += 0.05;
  move.duration_s = 2.0;
  runtime::Command fast = move;
  fast.duration_s = 0.001;
  std::size_t allocations = 0;
  core::ApplyOutcome outcome;
  for (const runtime::Command& c :
       {move, fast, command(runtime::CommandType::kContact, -0.004),
        command(runtime::CommandType::kHold), command(runtime::CommandType::kStop)}) {
    allocations += testing::countAllocations([&] { outcome = rig.core().apply(c); });
  }
  CHECK(allocations == 0);
  CHECK(outcome.result.refusal == Refusal::kNone);
}
