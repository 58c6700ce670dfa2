// Protocol conformance: the CANopen master against CiA 402 drive emulators over the virtual
// bus, on a manual clock (1 ms cycles, emulators polled every 50 us). Covers start-up, the
// state machine with faults and quick stop, SDO aborts and timeouts, heartbeat loss, EMCY,
// PDO decoding with units, 10% frame loss and a silent node, and no allocation in the cycle;
// issue 16: statusword bit 12 (a drive that ignores its target, item 2), the identity 0x1018
// against the board (item 5) and NMT Pre-operational after the stop (item 6).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <memory>
#include <string>
#include <vector>

#include "drivers/can/fault_injecting_port.hpp"
#include "drivers/can/virtual_bus.hpp"
#include "drivers/canopen/master.hpp"
#include "drivers/emulators/cia402_drive_emulator.hpp"
#include "support/alloc_counter.hpp"

using namespace ius;
using namespace ius::canopen;

namespace {

constexpr std::int64_t kCycle = can::kNsPerMs;
constexpr std::int64_t kTick = 50 * can::kNsPerUs;

struct Rig {
  Rig(int drives, const std::string& master_faults = "", const std::string& drive0_faults = "",
      std::uint32_t drive0_rated = 870,
      std::uint32_t drive0_product = emulators::kEmulatorProductCode)
      : name("co_" + std::to_string(getpid()) + "_" + std::to_string(counter++)) {
    can::VirtualBusPort::unlink(name);
    options.rates = can::BitRates{1000000, 0};
    options.clock = &clock;
    master_bus = std::make_unique<can::VirtualBusPort>(name, options);
    master_port = master_bus.get();
    if (!master_faults.empty()) {
      master_fault = std::make_unique<can::FaultInjectingPort>(*master_bus, master_faults, clock);
      master_port = master_fault.get();
    }
    config.drive_count = drives;
    for (int i = 0; i < drives; ++i) {
      config.drives[i].node_id = static_cast<std::uint8_t>(i + 1);
      config.drives[i].units.gear_ratio = 100;
      config.drives[i].units.encoder_counts_per_rev = 16384;
      config.drives[i].units.rated_torque_mnm = 870;
      config.drives[i].vendor_id = emulators::kEmulatorVendorId;  // as the board names them
      config.drives[i].product_code = emulators::kEmulatorProductCode;
      drive_buses.push_back(std::make_unique<can::VirtualBusPort>(name, options));
      can::Port* port = drive_buses.back().get();
      if (i == 0 && !drive0_faults.empty()) {
        drive0_fault = std::make_unique<can::FaultInjectingPort>(*port, drive0_faults, clock);
        port = drive0_fault.get();
      }
      emulators::DriveEmulatorConfig dc;
      dc.node_id = static_cast<std::uint8_t>(i + 1);
      dc.rated_torque_mnm = i == 0 ? drive0_rated : 870;
      if (i == 0) dc.product_code = drive0_product;
      drives_.push_back(std::make_unique<emulators::Cia402DriveEmulator>(*port, dc));
    }
    master = std::make_unique<Master>(*master_port, config);
    master->setSafeStateCallback(&Rig::onEvent, this);
  }
  ~Rig() { can::VirtualBusPort::unlink(name); }

  static void onEvent(void* self, const MasterEventInfo& info) {
    auto* rig = static_cast<Rig*>(self);
    if (rig->events.size() < rig->events.capacity()) rig->events.push_back(info);
  }
  void ticks(int n) {
    for (int i = 0; i < n; ++i) {
      clock.advance(kTick);
      for (auto& d : drives_) d->poll(clock.nowNs());
    }
  }
  // One control cycle: inputs, outputs, then the bus runs for 1 ms.
  void cycle() {
    master->cycle(clock.nowNs());
    ticks(static_cast<int>(kCycle / kTick));
  }
  StartupStatus startup(int max_ms = 2000) {
    StartupStatus s = StartupStatus::kInProgress;
    for (int i = 0; i < max_ms * 4 && s == StartupStatus::kInProgress; ++i) {
      s = master->startup(clock.nowNs());
      ticks(5);
    }
    return s;
  }
  bool runUntil(const std::function<bool()>& done, int max_cycles) {
    for (int i = 0; i < max_cycles; ++i) {
      if (done()) return true;
      cycle();
    }
    return done();
  }
  int countEvents(MasterEvent e, int drive = -2) const {
    int n = 0;
    for (const auto& ev : events) n += ev.event == e && (drive == -2 || ev.drive == drive);
    return n;
  }

  static inline int counter = 0;
  std::string name;
  can::ManualClock clock{can::kNsPerS};
  can::VirtualBusOptions options;
  std::unique_ptr<can::VirtualBusPort> master_bus;
  std::unique_ptr<can::FaultInjectingPort> master_fault, drive0_fault;
  can::Port* master_port = nullptr;
  std::vector<std::unique_ptr<can::VirtualBusPort>> drive_buses;
  std::vector<std::unique_ptr<emulators::Cia402DriveEmulator>> drives_;
  MasterConfig config;
  std::unique_ptr<Master> master;
  std::vector<MasterEventInfo> events = [] {
    std::vector<MasterEventInfo> v;
    v.reserve(64);
    return v;
  }();
};

}  // namespace

TEST_CASE("start-up configures every drive and CST torque reaches it in per-mille",
          "[canopen][master]") {
  Rig rig(3);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  for (int i = 0; i < 3; ++i) {
    CHECK(rig.drives_[i]->nmtState() == NmtState::kOperational);
    CHECK(rig.master->nmtState(i) == NmtState::kOperational);
  }
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  for (auto& d : rig.drives_) CHECK(d->driveState() == DriveState::kOperationEnabled);
  // 10 Nm on joint 1 = 0.1 Nm at the motor = 115 per-mille of 0.87 Nm; -2 Nm -> -23.
  rig.master->setTorque(0, 10.0);
  rig.master->setTorque(2, -2.0);
  rig.cycle();
  rig.cycle();
  CHECK(rig.drives_[0]->appliedTorquePermille() == 115);
  CHECK(rig.drives_[1]->appliedTorquePermille() == 0);
  CHECK(rig.drives_[2]->appliedTorquePermille() == -23);
  // Feedback: a quarter joint turn, one joint turn per second, 500 per-mille.
  rig.drives_[1]->setFeedback(409600, 1638400, 500);
  rig.cycle();
  rig.cycle();
  const JointFeedback& fb = rig.master->feedback(1);
  CHECK(fb.fresh);
  CHECK(fb.position_rad == Approx(3.14159265358979 / 2));
  CHECK(fb.velocity_rad_s == Approx(2 * 3.14159265358979));
  CHECK(fb.torque_nm == Approx(43.5));
  CHECK(fb.raw.position == 409600);
  CHECK(rig.events.empty());
}

TEST_CASE("an SDO abort during configuration fails start-up naming node, object and code",
          "[canopen][master][sdo]") {
  Rig rig(2);
  rig.drives_[1]->abortNextAccess(kTpdoMap, 2, abort::kNotMappable);
  REQUIRE(rig.startup() == StartupStatus::kFailed);
  const std::string error = rig.master->startupError();
  INFO(error);
  CHECK(error.find("node 2") != std::string::npos);
  CHECK(error.find("0x1A00:02") != std::string::npos);
  CHECK(error.find("0x06040041") != std::string::npos);
  CHECK(error.find("cannot be mapped") != std::string::npos);
  CHECK(rig.drives_[1]->sdoAborts() == 1);
}

TEST_CASE("the emulator's own aborts reach the master: a bad mode value",
          "[canopen][master][sdo]") {
  // The drive rejects CSP mode 99 with 0x06090030; the SDO client reports it.
  Rig rig(1);
  can::VirtualBusPort client_port(rig.name, rig.options);
  SdoClient client(1, 50 * can::kNsPerMs);
  rig.ticks(2);  // the drive boots
  client_port.send(client.startDownload(kModesOfOperation, 0, 99, 1, rig.clock.nowNs()));
  can::Frame f;
  for (int i = 0; i < 100 && client.poll(rig.clock.nowNs()) == SdoStatus::kBusy; ++i) {
    rig.ticks(1);
    while (client_port.receive(f)) client.onFrame(f);
  }
  CHECK(client.status() == SdoStatus::kAborted);
  CHECK(client.abortCode() == abort::kValueRange);
  // A read-only object and a missing object.
  client_port.send(client.startDownload(kStatusword, 0, 1, 2, rig.clock.nowNs()));
  for (int i = 0; i < 100 && client.poll(rig.clock.nowNs()) == SdoStatus::kBusy; ++i) {
    rig.ticks(1);
    while (client_port.receive(f)) client.onFrame(f);
  }
  CHECK(client.abortCode() == abort::kReadOnly);
  client_port.send(client.startUpload(0x2345, 0, rig.clock.nowNs()));
  for (int i = 0; i < 100 && client.poll(rig.clock.nowNs()) == SdoStatus::kBusy; ++i) {
    rig.ticks(1);
    while (client_port.receive(f)) client.onFrame(f);
  }
  CHECK(client.abortCode() == abort::kNoObject);
  client_port.send(client.startUpload(kRatedTorque, 0, rig.clock.nowNs()));
  for (int i = 0; i < 100 && client.poll(rig.clock.nowNs()) == SdoStatus::kBusy; ++i) {
    rig.ticks(1);
    while (client_port.receive(f)) client.onFrame(f);
  }
  CHECK(client.status() == SdoStatus::kDone);
  CHECK(client.uploadedValue() == 870);
  CHECK(client.uploadedSize() == 4);
}

TEST_CASE("a drive that stops answering SDOs times out start-up", "[canopen][master][sdo]") {
  Rig rig(2, "", "drop=1,dir=tx@0x581");
  REQUIRE(rig.startup() == StartupStatus::kFailed);
  const std::string error = rig.master->startupError();
  INFO(error);
  CHECK(error.find("node 1") != std::string::npos);
  CHECK(error.find("no answer within 50 ms") != std::string::npos);
}

TEST_CASE("a missing node fails start-up on the boot-up timeout", "[canopen][master]") {
  Rig rig(1);
  rig.config.drive_count = 2;
  rig.config.drives[1] = rig.config.drives[0];
  rig.config.drives[1].node_id = 9;
  rig.master = std::make_unique<Master>(*rig.master_port, rig.config);
  REQUIRE(rig.startup() == StartupStatus::kFailed);
  const std::string error = rig.master->startupError();
  INFO(error);
  CHECK(error.find("node 9") != std::string::npos);
  CHECK(error.find("0x709") != std::string::npos);
}

TEST_CASE("a rated torque that differs from the board fails start-up with both values",
          "[canopen][master]") {
  Rig rig(1, "", "", 900);
  REQUIRE(rig.startup() == StartupStatus::kFailed);
  const std::string error = rig.master->startupError();
  INFO(error);
  CHECK(error.find("900 mNm") != std::string::npos);
  CHECK(error.find("870") != std::string::npos);
}

TEST_CASE("heartbeat loss raises the safe-state callback within the timeout",
          "[canopen][master][heartbeat]") {
  Rig rig(2);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  for (int i = 0; i < 50; ++i) rig.cycle();
  REQUIRE(rig.events.empty());
  rig.drives_[1]->setSilent(true);  // the node dies
  const std::int64_t last_heard = rig.master->lastHeartbeatNs(1);
  REQUIRE(rig.runUntil([&] { return rig.countEvents(MasterEvent::kHeartbeatLost) > 0; }, 200));
  const MasterEventInfo* lost = nullptr;
  for (const auto& e : rig.events) {
    if (e.event == MasterEvent::kHeartbeatLost) lost = &e;
  }
  REQUIRE(lost);
  CHECK(lost->drive == 1);
  // Detected after the timeout, and no later than one cycle past it.
  CHECK(lost->time_ns - last_heard > rig.config.heartbeat_timeout_ns);
  CHECK(lost->time_ns - last_heard <= rig.config.heartbeat_timeout_ns + kCycle);
  CHECK(rig.master->heartbeatLost(1));
  CHECK_FALSE(rig.master->heartbeatLost(0));
  // It is reported once, and the missing feedback is reported too.
  for (int i = 0; i < 30; ++i) rig.cycle();
  CHECK(rig.countEvents(MasterEvent::kHeartbeatLost) == 1);
  CHECK(rig.countEvents(MasterEvent::kFeedbackLost, 1) == 1);
  CHECK(rig.countEvents(MasterEvent::kFeedbackLost, 0) == 0);
}

TEST_CASE("a drive fault: EMCY, fault event, no torque, then fault reset re-enables",
          "[canopen][master][fault]") {
  Rig rig(2);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  rig.master->setTorque(0, 20.0);
  rig.cycle();
  rig.cycle();
  REQUIRE(rig.drives_[0]->appliedTorquePermille() != 0);
  rig.drives_[0]->raiseFault(0x2310);  // continuous over-current
  REQUIRE(rig.runUntil([&] { return rig.master->feedback(0).state == DriveState::kFault; }, 5));
  CHECK(rig.countEvents(MasterEvent::kEmergency, 0) == 1);
  CHECK(rig.countEvents(MasterEvent::kDriveFault, 0) == 1);
  CHECK(rig.master->lastEmergency(0).error_code == 0x2310);
  CHECK(rig.drives_[0]->appliedTorquePermille() == 0);
  for (int i = 0; i < 5; ++i) rig.cycle();
  CHECK(rig.drives_[0]->driveState() == DriveState::kFault);  // no reset without a request
  CHECK(rig.drives_[1]->driveState() == DriveState::kOperationEnabled);
  rig.master->requestFaultReset(0);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 12));
  rig.cycle();
  rig.cycle();
  CHECK(rig.drives_[0]->appliedTorquePermille() == 230);
  CHECK(rig.countEvents(MasterEvent::kDriveFault, 0) == 1);
}

TEST_CASE("quick stop removes torque and re-enabling restores it", "[canopen][master]") {
  Rig rig(1);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  rig.master->setTorque(0, 5.0);
  rig.cycle();
  rig.cycle();
  CHECK(rig.drives_[0]->appliedTorquePermille() == 57);
  rig.master->setGoal(DriveGoal::kQuickStop);
  REQUIRE(rig.runUntil(
      [&] { return rig.master->feedback(0).state == DriveState::kQuickStopActive; }, 5));
  CHECK(rig.drives_[0]->appliedTorquePermille() == 0);
  CHECK(rig.master->commandedPermille(0) == 0);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 5));
  rig.cycle();
  rig.cycle();
  CHECK(rig.drives_[0]->appliedTorquePermille() == 57);
}

TEST_CASE("with 10% frame loss the master keeps cycling with bounded missed feedback",
          "[canopen][master][faults]") {
  Rig rig(2, "drop=0.1,seed=7");
  REQUIRE(rig.startup(5000) == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 30));
  rig.master->setTorque(0, 10.0);
  std::uint32_t worst_gap = 0;
  int enabled_cycles = 0;
  const int cycles = 2000;
  for (int i = 0; i < cycles; ++i) {
    rig.cycle();
    for (int d = 0; d < 2; ++d)
      worst_gap = std::max(worst_gap, rig.master->feedback(d).consecutive_missed);
    enabled_cycles += rig.drives_[0]->driveState() == DriveState::kOperationEnabled;
  }
  const double missed = static_cast<double>(rig.master->feedback(0).missed_total) / cycles;
  INFO("missed fraction " << missed << ", worst gap " << worst_gap);
  // Feedback is lost when the SYNC or the TPDO is dropped: ~19% of cycles.
  CHECK(missed > 0.10);
  CHECK(missed < 0.30);
  CHECK(worst_gap <= 8);
  CHECK(enabled_cycles == cycles);
  CHECK(rig.countEvents(MasterEvent::kHeartbeatLost) == 0);
  CHECK(rig.countEvents(MasterEvent::kFeedbackLost) == 0);
  CHECK(rig.drives_[0]->appliedTorquePermille() == 115);
  CHECK(rig.master_fault->faults().dropped > 0);
}

TEST_CASE("a silent node (fault injector) is detected by its heartbeat",
          "[canopen][master][faults]") {
  Rig rig(2, "", "silent=1500ms");
  REQUIRE(rig.startup() == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  REQUIRE(rig.runUntil([&] { return rig.countEvents(MasterEvent::kHeartbeatLost) > 0; }, 3000));
  CHECK(rig.events.front().event != MasterEvent::kDriveFault);
  int lost_drive = -1;
  for (const auto& e : rig.events) {
    if (e.event == MasterEvent::kHeartbeatLost) lost_drive = e.drive;
  }
  CHECK(lost_drive == 0);
  CHECK(rig.clock.nowNs() - can::kNsPerS >= 1500 * can::kNsPerMs);
}

TEST_CASE("the master's cycle does not allocate", "[canopen][master][rt]") {
  Rig rig(2, "drop=0.05,seed=1");
  REQUIRE(rig.startup(5000) == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 20);
  const std::size_t allocations = testing::countAllocations([&] {
    for (int i = 0; i < 200; ++i) {
      rig.master->processInputs(rig.clock.nowNs());
      rig.master->setTorque(0, 0.01 * i);
      rig.master->sendOutputs(rig.clock.nowNs());
      rig.ticks(20);
    }
  });
  CHECK(allocations == 0);
}

TEST_CASE("bad master configurations are rejected naming the field", "[canopen][master]") {
  can::ManualClock clock;
  const std::string name = "co_bad_" + std::to_string(getpid());
  can::VirtualBusPort::unlink(name);
  can::VirtualBusOptions options;
  options.clock = &clock;
  can::VirtualBusPort port(name, options);
  MasterConfig config;
  config.drive_count = 0;
  CHECK_THROWS_WITH(Master(port, config), Catch::Contains("drive_count = 0"));
  config.drive_count = 1;
  config.drives[0].node_id = 0;
  CHECK_THROWS_WITH(Master(port, config), Catch::Contains("node_id = 0"));
  config.drives[0].node_id = 3;
  config.drives[0].units.gear_ratio = 0;
  CHECK_THROWS_WITH(Master(port, config), Catch::Contains("gear_ratio"));
  can::VirtualBusPort::unlink(name);
}

TEST_CASE("a drive whose master stops sending SYNC faults and removes torque",
          "[canopen][emulator]") {
  Rig rig(1);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  rig.master->setTorque(0, 10.0);
  for (int i = 0; i < 5; ++i) rig.cycle();
  REQUIRE(rig.drives_[0]->appliedTorquePermille() == 115);
  // The master process dies: no more cycles, the bus stays up.
  const std::int64_t stopped = rig.clock.nowNs();
  int ticks = 0;
  while (rig.drives_[0]->driveState() == DriveState::kOperationEnabled && ticks < 4000) {
    rig.ticks(1);
    ++ticks;
  }
  CHECK(rig.drives_[0]->appliedTorquePermille() == 0);
  CHECK(rig.clock.nowNs() - stopped > 49 * can::kNsPerMs);
  CHECK(rig.clock.nowNs() - stopped <= 51 * can::kNsPerMs);
  // The master, back, sees the EMCY and the fault.
  rig.cycle();
  rig.cycle();
  // CiA 301 0x8100 (communication): the drive consumes no heartbeat, so not 0x8130.
  CHECK(rig.master->lastEmergency(0).error_code == 0x8100);
  CHECK(rig.master->feedback(0).state == DriveState::kFault);
}

namespace {
// Every frame a passive node on the rig's bus has seen since the last call.
std::vector<can::Frame> drainAll(can::VirtualBusPort& port) {
  std::vector<can::Frame> frames;
  can::Frame f;
  while (port.receive(f)) frames.push_back(f);
  return frames;
}
}  // namespace

TEST_CASE("issue 16 item 2: statusword bit 12 - the master sees a drive that ignores its target",
          "[canopen][master][issue16]") {
  Rig rig(2);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  rig.master->setTorque(0, 10.0);
  rig.cycle();
  rig.cycle();
  // Operation enabled in CST and following: 0x1237 (bit 12 "target torque followed").
  CHECK(rig.master->feedback(0).raw.statusword == 0x1237);
  CHECK(rig.master->followsTarget(0));
  CHECK(rig.master->followsTarget(1));
  CHECK(rig.drives_[0]->appliedTorquePermille() == 115);

  rig.drives_[0]->setTargetIgnored(true);
  rig.cycle();
  rig.cycle();
  const JointFeedback& fb = rig.master->feedback(0);
  CHECK(fb.state == DriveState::kOperationEnabled);  // the state alone looks fine
  CHECK(fb.raw.statusword == 0x0237);
  CHECK_FALSE(rig.master->followsTarget(0));  // at once: the loop is open
  CHECK(rig.master->followsTarget(1));
  CHECK(rig.drives_[0]->appliedTorquePermille() == 0);
  for (int i = 0; i < 5; ++i) rig.cycle();
  CHECK(rig.countEvents(MasterEvent::kTargetIgnored, 0) == 1);  // once, after 3 cycles
  CHECK(rig.countEvents(MasterEvent::kTargetIgnored, 1) == 0);

  rig.drives_[0]->setTargetIgnored(false);
  rig.cycle();
  rig.cycle();
  CHECK(rig.master->followsTarget(0));
  CHECK(rig.drives_[0]->appliedTorquePermille() == 115);
  // Not operation enabled: bit 12 means nothing and is not reported as followed.
  rig.master->setGoal(DriveGoal::kDisabled);
  REQUIRE(rig.runUntil(
      [&] { return rig.master->feedback(0).state != DriveState::kOperationEnabled; }, 5));
  rig.cycle();
  CHECK_FALSE(rig.master->followsTarget(0));
  CHECK((rig.master->feedback(0).raw.statusword & kStatusTargetFollowed) == 0);
  CHECK(rig.countEvents(MasterEvent::kTargetIgnored) == 1);
}

TEST_CASE("issue 16 item 5: a node whose identity 0x1018 is not the board's is refused",
          "[canopen][master][issue16]") {
  SECTION("matching identity: start-up reads 0x1018:01 and :02 before configuring") {
    Rig rig(1);
    can::VirtualBusPort listener(rig.name, rig.options);
    REQUIRE(rig.startup() == StartupStatus::kReady);
    std::vector<std::uint8_t> requested_subs;
    bool configured_before_identity = false;
    for (const can::Frame& f : drainAll(listener)) {
      if (f.id() != kSdoRxBase + 1) continue;
      const std::uint16_t index = can::getU16(f.data() + 1);
      if (f.data()[0] == 0x40 && index == kIdentity) requested_subs.push_back(f.data()[3]);
      if ((f.data()[0] & 0xE0) == 0x20 && requested_subs.size() < 2)
        configured_before_identity = true;
    }
    CHECK(requested_subs == std::vector<std::uint8_t>{kIdentityVendorId, kIdentityProductCode});
    CHECK_FALSE(configured_before_identity);
  }
  SECTION("a different product code on node 1") {
    Rig rig(1, "", "", 870, 0x00001234);
    REQUIRE(rig.startup() == StartupStatus::kFailed);
    const std::string error = rig.master->startupError();
    INFO(error);
    CHECK(error.find("node 1") != std::string::npos);
    CHECK(error.find("0x1018:02") != std::string::npos);
    CHECK(error.find("product code = 0x00001234") != std::string::npos);
    CHECK(error.find("product_code = 0x00000402") != std::string::npos);
    // Refused before anything was configured or started.
    CHECK(rig.drives_[0]->nmtState() == NmtState::kPreOperational);
    CHECK(rig.drives_[0]->syncsSeen() == 0);
  }
  SECTION("a different vendor") {
    Rig rig(2);
    rig.config.drives[1].vendor_id = 0x000000FB;
    rig.master = std::make_unique<Master>(*rig.master_port, rig.config);
    REQUIRE(rig.startup() == StartupStatus::kFailed);
    const std::string error = rig.master->startupError();
    INFO(error);
    CHECK(error.find("node 2") != std::string::npos);
    CHECK(error.find("vendor id = 0x49555300") != std::string::npos);
    CHECK(error.find("vendor_id = 0x000000FB") != std::string::npos);
  }
}

TEST_CASE("issue 16 item 6: after the stop the master puts every node into NMT Pre-operational",
          "[canopen][master][issue16]") {
  Rig rig(2);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  // The category-1 stop's end: torque off, the drives leave Operation Enabled.
  rig.master->setGoal(DriveGoal::kDisabled);
  REQUIRE(rig.runUntil(
      [&] { return rig.drives_[0]->brakeEngaged() && rig.drives_[1]->brakeEngaged(); }, 5));
  can::VirtualBusPort listener(rig.name, rig.options);
  rig.master->commandNmt(NmtCommand::kPreOperational);
  REQUIRE(rig.runUntil([&] { return rig.master->allInNmtState(NmtState::kPreOperational); }, 30));
  for (auto& d : rig.drives_) CHECK(d->nmtState() == NmtState::kPreOperational);
  for (int i = 0; i < 20; ++i) rig.cycle();
  CHECK(rig.countEvents(MasterEvent::kNodeStateChanged) == 0);  // the state we asked for
  CHECK(rig.countEvents(MasterEvent::kHeartbeatLost) == 0);
  const auto frames = drainAll(listener);
  int nmt = 0, rpdos = 0, syncs = 0, tpdos = 0, heartbeats = 0;
  for (const can::Frame& f : frames) {
    if (f.id() == kNmtId) {
      CHECK(f.data()[0] == 0x80);
      CHECK((f.data()[1] == 1 || f.data()[1] == 2));
      ++nmt;
    }
    rpdos += (f.id() & 0x780) == kRpdoBase[0];
    tpdos += (f.id() & 0x780) == kTpdoBase[0] || (f.id() & 0x780) == kTpdoBase[1];
    syncs += f.id() == kSyncId;
    heartbeats += (f.id() & 0x780) == kHeartbeatBase && f.data()[0] == 0x7F;
  }
  CHECK(nmt == 2);
  CHECK(rpdos == 0);  // no PDOs towards pre-operational nodes
  CHECK(tpdos == 0);  // the NMT command wins arbitration over the next SYNC
  CHECK(syncs > 20);
  CHECK(heartbeats >= 2);
  // A node that leaves the commanded state is still reported.
  rig.drives_[1]->powerCycle(rig.clock.nowNs());
  rig.cycle();
  rig.cycle();
  CHECK(rig.countEvents(MasterEvent::kNodeStateChanged, 1) == 1);
}

// ---- Issue 16: the drive emulator is as strict as a real CiA 301 / 402 drive ----

namespace {
// An independent SDO client on its own port of the rig's bus (as a commissioning tool would be).
struct SdoTool {
  SdoTool(Rig& rig, std::uint8_t node)
      : rig(rig), port(rig.name, rig.options), client(node, 20 * can::kNsPerMs) {}
  SdoStatus run(const can::Frame& request) {
    port.send(request);
    can::Frame f;
    SdoStatus s = SdoStatus::kBusy;
    for (int i = 0; i < 1000 && (s = client.poll(rig.clock.nowNs())) == SdoStatus::kBusy; ++i) {
      rig.ticks(1);
      while (port.receive(f)) client.onFrame(f);
    }
    return s;
  }
  SdoStatus upload(std::uint16_t index, std::uint8_t sub) {
    return run(client.startUpload(index, sub, rig.clock.nowNs()));
  }
  SdoStatus download(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                     std::uint8_t size) {
    return run(client.startDownload(index, sub, value, size, rig.clock.nowNs()));
  }
  Rig& rig;
  can::VirtualBusPort port;
  SdoClient client;
};

std::vector<can::Frame> emcysOf(const std::vector<can::Frame>& frames, std::uint8_t node) {
  std::vector<can::Frame> out;
  for (const can::Frame& f : frames) {
    if (f.id() == kEmcyBase + node) out.push_back(f);
  }
  return out;
}
}  // namespace

TEST_CASE("issue 16 item 1: every PDO is a classic CiA 301 frame of at most 8 bytes",
          "[canopen][emulator][issue16]") {
  Rig rig(2);
  can::VirtualBusPort listener(rig.name, rig.options);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  rig.drives_[1]->setFeedback(409600, 1638400, 500);
  for (int i = 0; i < 5; ++i) rig.cycle();
  int rpdo1 = 0, tpdo1 = 0, tpdo2 = 0;
  for (const can::Frame& f : drainAll(listener)) {
    INFO("id 0x" << std::hex << f.id() << " len " << std::dec << int(f.size()));
    CHECK_FALSE(f.fd);
    CHECK(f.size() <= 8);
    const std::uint32_t function = f.id() & 0x780;
    if (function == kRpdoBase[0]) {
      CHECK(f.size() == kRpdo1Bytes);
      ++rpdo1;
    }
    if (function == kTpdoBase[0]) {
      CHECK(f.size() == kTpdo1Bytes);
      ++tpdo1;
    }
    if (function == kTpdoBase[1]) {
      CHECK(f.size() == kTpdo2Bytes);
      ++tpdo2;
    }
    CHECK((function != kTpdoBase[2] && function != kTpdoBase[3]));
  }
  CHECK(rpdo1 >= 10);
  CHECK(tpdo1 >= 10);
  CHECK(tpdo2 == tpdo1);  // the 96 bits of feedback: TPDO1 + TPDO2 every SYNC
  // All 96 bits arrive: velocity from TPDO2, the rest from TPDO1.
  CHECK(rig.master->feedback(1).raw.velocity == 1638400);
  CHECK(rig.master->feedback(1).raw.position == 409600);
  CHECK(rig.master->feedback(1).raw.torque == 500);
  // A 12-byte mapping does not fit a classic PDO: the drive refuses it (0x06040042).
  SdoTool tool(rig, 2);
  REQUIRE(tool.download(kTpdoComm + 2, 1, 0xC0000382, 4) == SdoStatus::kAborted);  // no TPDO3
  REQUIRE(tool.download(kTpdoComm, 1, 0xC0000182, 4) == SdoStatus::kDone);
  REQUIRE(tool.download(kTpdoMap, 0, 0, 1) == SdoStatus::kDone);
  REQUIRE(tool.download(kTpdoMap, 4, mapEntry(kVelocityActual, 0, 32), 4) == SdoStatus::kDone);
  CHECK(tool.download(kTpdoMap, 0, 4, 1) == SdoStatus::kAborted);
  CHECK(tool.client.abortCode() == abort::kPdoTooLong);
}

TEST_CASE("issue 16 item 3: EMCY carries the error class and is followed by the error reset",
          "[canopen][emulator][issue16]") {
  Rig rig(1);
  can::VirtualBusPort listener(rig.name, rig.options);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  rig.drives_[0]->raiseFault(emcy::kContinuousOvercurrent);
  REQUIRE(rig.runUntil([&] { return rig.master->feedback(0).state == DriveState::kFault; }, 5));
  CHECK(rig.master->lastEmergency(0).error_register == 0x03);  // generic + current
  CHECK(rig.master->lastEmergency(0).active);
  CHECK(rig.drives_[0]->errorActive());
  rig.master->requestFaultReset(0);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 12));
  rig.cycle();
  const auto emcys = emcysOf(drainAll(listener), 1);
  REQUIRE(emcys.size() == 2);
  CHECK(can::getU16(emcys[0].data()) == 0x2310);
  CHECK(emcys[0].data()[2] == 0x03);
  CHECK(can::getU16(emcys[1].data()) == 0x0000);  // "error reset": no error left
  CHECK(emcys[1].data()[2] == 0x00);
  CHECK_FALSE(rig.master->lastEmergency(0).active);
  CHECK_FALSE(rig.drives_[0]->errorActive());
  CHECK(rig.countEvents(MasterEvent::kEmergency, 0) == 1);  // the reset is no event
  // The error register object agrees.
  SdoTool tool(rig, 1);
  REQUIRE(tool.upload(kErrorRegister, 0) == SdoStatus::kDone);
  CHECK(tool.client.uploadedValue() == 0);
  // Error classes by the code's first digit (CiA 301 table 47).
  CHECK(emcy::errorRegisterFor(0x3210) == 0x05);  // voltage
  CHECK(emcy::errorRegisterFor(0x4310) == 0x09);  // temperature
  CHECK(emcy::errorRegisterFor(0x8130) == 0x11);  // communication
  CHECK(emcy::errorRegisterFor(0xFF01) == 0x81);  // manufacturer
  CHECK(emcy::errorRegisterFor(0x0000) == 0x00);
}

TEST_CASE("issue 16 item 3: a lost heartbeat with torque off is reset when the master is back",
          "[canopen][emulator][issue16]") {
  Rig rig(1);
  can::VirtualBusPort listener(rig.name, rig.options);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  // A consumer of node 0x7F's heartbeat every 20 ms (what a master writes to 0x1016:01).
  SdoTool tool(rig, 1);
  REQUIRE(tool.download(0x1016, 1, (0x7Fu << 16) | 20u, 4) == SdoStatus::kDone);
  const std::uint8_t beat[1] = {0x05};
  tool.port.send(can::makeFrame(kHeartbeatBase + 0x7F, beat));
  for (int i = 0; i < 40; ++i) rig.cycle();  // no more heartbeats: lost after 20 ms
  tool.port.send(can::makeFrame(kHeartbeatBase + 0x7F, beat));
  for (int i = 0; i < 3; ++i) rig.cycle();
  const auto emcys = emcysOf(drainAll(listener), 1);
  REQUIRE(emcys.size() == 2);
  CHECK(can::getU16(emcys[0].data()) == 0x8130);  // it does consume a heartbeat here
  CHECK(emcys[0].data()[2] == 0x11);              // generic + communication
  CHECK(emcys[0].data()[3] == 0x02);              // cause: heartbeat
  CHECK(can::getU16(emcys[1].data()) == 0x0000);
  CHECK_FALSE(rig.drives_[0]->errorActive());
}

TEST_CASE("issue 16 item 4: in NMT Stopped a drive answers only NMT and sends only heartbeats",
          "[canopen][emulator][issue16]") {
  Rig rig(1);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  SdoTool tool(rig, 1);
  REQUIRE(tool.upload(kRatedTorque, 0) == SdoStatus::kDone);
  can::VirtualBusPort listener(rig.name, rig.options);
  const std::uint8_t stop[2] = {static_cast<std::uint8_t>(NmtCommand::kStop), 1};
  tool.port.send(can::makeFrame(kNmtId, stop));
  rig.ticks(4);
  REQUIRE(rig.drives_[0]->nmtState() == NmtState::kStopped);
  CHECK(tool.upload(kRatedTorque, 0) == SdoStatus::kTimedOut);  // no SDO answer
  CHECK(tool.download(kMaxTorque, 0, 100, 2) == SdoStatus::kTimedOut);
  for (int i = 0; i < 20; ++i) rig.cycle();                  // SYNCs: no TPDO
  rig.drives_[0]->raiseFault(emcy::kContinuousOvercurrent);  // no EMCY either
  for (int i = 0; i < 3; ++i) rig.cycle();
  int heartbeats = 0;
  for (const can::Frame& f : drainAll(listener)) {
    if (f.id() == kHeartbeatBase + 1) {
      CHECK(f.data()[0] == 0x04);
      ++heartbeats;
      continue;
    }
    // Everything else is the master's (NMT, SYNC, RPDO) or the tool's requests.
    const bool from_drive = f.id() == kSdoTxBase + 1 || f.id() == kEmcyBase + 1 ||
                            (f.id() & 0x780) == kTpdoBase[0] || (f.id() & 0x780) == kTpdoBase[1];
    INFO("id 0x" << std::hex << f.id());
    CHECK_FALSE(from_drive);
  }
  CHECK(heartbeats >= 2);  // error control goes on
  // Pre-operational again: SDO answers (the write stayed undone).
  const std::uint8_t preop[2] = {static_cast<std::uint8_t>(NmtCommand::kPreOperational), 1};
  tool.port.send(can::makeFrame(kNmtId, preop));
  rig.ticks(4);
  REQUIRE(tool.upload(kMaxTorque, 0) == SdoStatus::kDone);
  CHECK(tool.client.uploadedValue() == 3000);
}

TEST_CASE("issue 16 item 7: TPDO COB-IDs say no RTR and SYNC loss is no heartbeat error",
          "[canopen][emulator][issue16]") {
  Rig rig(1);
  REQUIRE(rig.startup() == StartupStatus::kReady);
  SdoTool tool(rig, 1);
  REQUIRE(tool.upload(kTpdoComm, 1) == SdoStatus::kDone);
  CHECK(tool.client.uploadedValue() == 0x40000181);  // bit 30: no remote request
  REQUIRE(tool.upload(kTpdoComm + 1, 1) == SdoStatus::kDone);
  CHECK(tool.client.uploadedValue() == 0x40000281);
  // The drive refuses a COB-ID that would allow RTR (it cannot answer them).
  CHECK(tool.download(kTpdoComm, 1, 0x80000181, 4) == SdoStatus::kAborted);
  CHECK(tool.client.abortCode() == abort::kValueRange);
  // A remote request for TPDO1 gets no answer.
  can::VirtualBusPort listener(rig.name, rig.options);
  tool.port.send(can::makeRemoteFrame(0x181, 8));
  rig.ticks(20);
  for (const can::Frame& f : drainAll(listener)) {
    if (!f.isRemote()) CHECK(f.id() != 0x181);  // the request itself is on the bus
  }
  // SYNC lost with torque on: 0x8100 communication (cause byte 0x01), not 0x8130.
  rig.master->setGoal(DriveGoal::kOperationEnabled);
  REQUIRE(rig.runUntil([&] { return rig.master->allOperationEnabled(); }, 10));
  while (rig.drives_[0]->driveState() == DriveState::kOperationEnabled) rig.ticks(1);
  rig.ticks(20);
  const auto emcys = emcysOf(drainAll(listener), 1);
  REQUIRE(emcys.size() == 1);
  CHECK(can::getU16(emcys[0].data()) == emcy::kCommunication);
  CHECK(emcys[0].data()[2] == 0x11);
  CHECK(emcys[0].data()[3] == 0x01);
}
