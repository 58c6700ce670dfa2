// Protocol conformance: the CANopen master against CiA 402 drive emulators over the virtual
// bus, on a manual clock (1 ms cycles, emulators polled every 50 us). Covers start-up, the
// state machine with faults and quick stop, SDO aborts and timeouts, heartbeat loss, EMCY,
// PDO decoding with units, 10% frame loss and a silent node, and no allocation in the cycle.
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
  Rig(int drives, bool fd, const std::string& master_faults = "",
      const std::string& drive0_faults = "", std::uint32_t drive0_rated = 870)
      : name("co_" + std::to_string(getpid()) + "_" + std::to_string(counter++)) {
    can::VirtualBusPort::unlink(name);
    options.rates = can::BitRates{1000000, fd ? 5000000u : 0u};
    options.fd = fd;
    options.clock = &clock;
    master_bus = std::make_unique<can::VirtualBusPort>(name, options);
    master_port = master_bus.get();
    if (!master_faults.empty()) {
      master_fault = std::make_unique<can::FaultInjectingPort>(*master_bus, master_faults, clock);
      master_port = master_fault.get();
    }
    config.drive_count = drives;
    config.fd = fd;
    for (int i = 0; i < drives; ++i) {
      config.drives[i].node_id = static_cast<std::uint8_t>(i + 1);
      config.drives[i].units.gear_ratio = 100;
      config.drives[i].units.encoder_counts_per_rev = 16384;
      config.drives[i].units.rated_torque_mnm = 870;
      drive_buses.push_back(std::make_unique<can::VirtualBusPort>(name, options));
      can::Port* port = drive_buses.back().get();
      if (i == 0 && !drive0_faults.empty()) {
        drive0_fault = std::make_unique<can::FaultInjectingPort>(*port, drive0_faults, clock);
        port = drive0_fault.get();
      }
      emulators::DriveEmulatorConfig dc;
      dc.node_id = static_cast<std::uint8_t>(i + 1);
      dc.rated_torque_mnm = i == 0 ? drive0_rated : 870;
      dc.fd = fd;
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
  const bool fd = GENERATE(false, true);
  INFO((fd ? "CAN FD" : "classical CAN"));
  Rig rig(3, fd);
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
  Rig rig(2, false);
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
  Rig rig(1, false);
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
  Rig rig(2, false, "", "drop=1,dir=tx@0x581");
  REQUIRE(rig.startup() == StartupStatus::kFailed);
  const std::string error = rig.master->startupError();
  INFO(error);
  CHECK(error.find("node 1") != std::string::npos);
  CHECK(error.find("no answer within 50 ms") != std::string::npos);
}

TEST_CASE("a missing node fails start-up on the boot-up timeout", "[canopen][master]") {
  Rig rig(1, false);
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
  Rig rig(1, false, "", "", 900);
  REQUIRE(rig.startup() == StartupStatus::kFailed);
  const std::string error = rig.master->startupError();
  INFO(error);
  CHECK(error.find("900 mNm") != std::string::npos);
  CHECK(error.find("870") != std::string::npos);
}

TEST_CASE("heartbeat loss raises the safe-state callback within the timeout",
          "[canopen][master][heartbeat]") {
  Rig rig(2, true);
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
  Rig rig(2, false);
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
  Rig rig(1, true);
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
  Rig rig(2, true, "drop=0.1,seed=5");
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
  Rig rig(2, false, "", "silent=1500ms");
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
  Rig rig(2, true, "drop=0.05,seed=1");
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
  config.fd = true;
  CHECK_THROWS_WITH(Master(port, config), Catch::Contains("CAN FD disabled"));
  can::VirtualBusPort::unlink(name);
}

TEST_CASE("a drive whose master stops sending SYNC faults and removes torque",
          "[canopen][emulator]") {
  Rig rig(1, false);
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
  CHECK(rig.master->lastEmergency(0).error_code == 0x8130);
  CHECK(rig.master->feedback(0).state == DriveState::kFault);
}
