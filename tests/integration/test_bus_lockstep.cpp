// In-process lockstep over the virtual CAN buses (issue 4 items 5, 6, 9): the bus simulator
// (plant, CiA 402 drive and F/T emulators) and ius-control's CAN I/O, controller and safety
// monitor on one simulated clock. Hold, then contact on the dome; 10% frame loss; a lost node.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>

#include "bus_rig.hpp"
#include "support/alloc_counter.hpp"

using namespace ius;
using integration::BusRig;
using integration::BusRigOptions;

namespace {

board::Board simBoard() {
  board::Board board = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  // A coarser probe-face grid than the board's (same stiffness per area): fast under ASan.
  board.plant->tissue.samples_length = 10;
  board.plant->tissue.samples_width = 3;
  return board;
}

// Safety events other than the operator's own resets (the rig's start-up sends one).
std::size_t faultEvents(const safety::EventLog& log) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < log.size(); ++i) n += log[i].watch != safety::Watch::kReset;
  return n;
}

runtime::Command contactCommand(double d) {
  runtime::Command c;
  c.type = runtime::CommandType::kContact;
  c.distance_m = d;
  return c;
}

}  // namespace

TEST_CASE("bus lockstep: hold, then contact on the dome for 10 simulated seconds", "[contact]") {
  BusRig rig(simBoard(), BusRigOptions{});
  REQUIRE(rig.startup());
  const double t0 = rig.timeS();
  // Hold for 2 s: the arm stays where the drives were enabled.
  double hold_error = 0.0;
  for (int i = 0; i < 2000; ++i) {
    rig.cycle();
    if (i > 500) hold_error = std::max(hold_error, rig.holdError());
  }
  CHECK(hold_error < 0.005);
  CHECK(rig.sim().plant().state().contact.samples_in_contact == 0);
  // Contact: 4 mm into the tissue along the normal at the probe's own (s1, s2).
  REQUIRE(rig.command(contactCommand(-0.004)).refusal == runtime::Refusal::kNone);
  double force = 0.0;
  while (rig.timeS() - t0 < 10.0) {
    rig.cycle();
    force = rig.normalForce();
  }
  std::printf("bus lockstep: hold error %.2e rad, contact force %.3f N (true %.3f N)\n", hold_error,
              force, rig.sim().plant().state().contact.force.norm());
  if (faultEvents(rig.core().safetyData().log) > 0) {
    const auto& e = rig.core().safetyData().log.newest();
    std::printf("safety: %s cause %s at cycle %lld\n",
                safety::toString(rig.core().safetyData().state), safety::toString(e.watch),
                static_cast<long long>(e.cycle));
    std::printf("  value %g limit %g index %d\n", e.value, e.limit, e.index);
  }
  CHECK(force > 0.3);
  CHECK(rig.sim().plant().state().contact.force.norm() > 0.3);
  CHECK(faultEvents(rig.core().safetyData().log) == 0);
  CHECK(rig.core().safetyData().state == safety::SafetyState::kNormal);
  CHECK(rig.io().masterEvents() == 0);
  CHECK(rig.sim().allEnabled());
  for (int m = 0; m < rig.io().masterCount(); ++m) {
    CHECK(rig.io().master(m).statistics().send_failures == 0);
  }
}

TEST_CASE("bus lockstep: the control side of a cycle allocates nothing") {
  BusRig rig(simBoard(), BusRigOptions{});
  REQUIRE(rig.startup());
  rig.runFor(0.1);
  std::size_t allocations = 0;
  for (int i = 0; i < 100; ++i) {
    allocations += testing::countAllocations([&] { rig.controlSide(); });
    rig.sim().advance(1000000);
  }
  CHECK(allocations == 0);
}

TEST_CASE("bus lockstep: control holds with 10% frame loss on every control-side port") {
  board::Board board = simBoard();
  // Each lost SYNC or TPDO ages that joint's feedback by a period; with 10% loss, three in a row
  // happen every few hundred cycles, so the 3 ms age limit would (rightly) stop the arm. The
  // fault-tolerant setting is 10 ms (0.19^10 ~ 1e-7 per cycle).
  board.limits.input_age_s.joints = 0.010;
  board.limits.input_age_s.ft = 0.010;
  BusRigOptions options;
  options.control_faults = "drop=0.1,seed=7";
  BusRig rig(board, options);
  REQUIRE(rig.startup(5000));
  double hold_error = 0.0;
  for (int i = 0; i < 3000; ++i) {
    rig.cycle();
    if (i > 500) hold_error = std::max(hold_error, rig.holdError());
  }
  std::printf("10%% loss: hold error %.2e rad\n", hold_error);
  CHECK(hold_error < 0.005);
  CHECK(rig.core().safetyData().state == safety::SafetyState::kNormal);
  CHECK(faultEvents(rig.core().safetyData().log) == 0);
  CHECK(rig.sim().allEnabled());
}

TEST_CASE("bus lockstep: a silent node stops the arm and the brakes hold it") {
  BusRig rig(simBoard(), BusRigOptions{});
  REQUIRE(rig.startup());
  rig.runFor(0.5);
  rig.sim().drive(3).setSilent(true);  // joint 4's drive dies
  rig.runFor(1.0);
  const auto& safety = rig.core().safetyData();
  std::printf("silent node: safety state %s (cause %s), master events %llu (last %s)\n",
              safety::toString(safety.state), safety::toString(safety.cause),
              static_cast<unsigned long long>(rig.io().masterEvents()),
              canopen::masterEventName(rig.io().lastEvent().event));
  for (std::size_t i = 0; i < safety.log.size(); ++i) {
    std::printf("  event at cycle %lld: %s -> %s\n", static_cast<long long>(safety.log[i].cycle),
                safety::toString(safety.log[i].watch), safety::toString(safety.log[i].reaction));
  }
  // A lost node is a category-1 stop: the other joints still report and are damped to rest,
  // then the torque goes off and the brakes hold.
  CHECK(safety.state == safety::SafetyState::kStop1);
  CHECK(safety.cause == safety::Watch::kJointLost);
  CHECK(rig.io().masterEvents() > 0);
  CHECK(!rig.output().torque_enabled);
  CHECK(rig.sim().plant().brakesEngaged());
  // The arm came to rest where it was: no fall.
  CHECK(rig.sim().plant().state().qdot_true.cwiseAbs().maxCoeff() < 1e-6);
  CHECK(rig.holdError() < 0.02);
}
