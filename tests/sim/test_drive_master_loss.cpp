// Issue 10 item 12 (the drive side): a CiA 402 drive emulator whose master stops, as a real
// drive does, removes its torque and engages its brake by itself, reports the cause by EMCY (0x8100
// for a lost SYNC, 0x8130 for a lost consumed heartbeat), and reaches Fault without any further
// SYNC. A bare host port plays the master with raw frames on a virtual bus and a manual clock (1 ms
// SYNC, the drive polled every 50 us).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "drivers/can/can_frame.hpp"
#include "drivers/can/clock.hpp"
#include "drivers/can/virtual_bus.hpp"
#include "drivers/canopen/canopen_ids.hpp"
#include "drivers/emulators/cia402_drive_emulator.hpp"

using namespace ius;
using canopen::DriveState;

namespace {

constexpr std::int64_t kTick = 50 * can::kNsPerUs;
constexpr std::uint8_t kNode = 3;
constexpr std::uint8_t kControllerNode = 0x7F;

struct HostRig {
  explicit HostRig(const emulators::DriveEmulatorConfig& config)
      : name("drvloss_" + std::to_string(getpid()) + "_" + std::to_string(counter++)) {
    can::VirtualBusPort::unlink(name);
    options.rates = can::BitRates{1000000, 0};
    options.clock = &clock;
    host = std::make_unique<can::VirtualBusPort>(name, options);
    drive_port = std::make_unique<can::VirtualBusPort>(name, options);
    drive = std::make_unique<emulators::Cia402DriveEmulator>(*drive_port, config);
  }
  ~HostRig() { can::VirtualBusPort::unlink(name); }

  void send(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
    const std::vector<std::uint8_t> data(bytes);
    REQUIRE(host->send(can::makeFrame(id, data)) == can::SendStatus::kOk);
  }
  void ticks(int n) {
    for (int i = 0; i < n; ++i) {
      clock.advance(kTick);
      host->pump();
      drive->poll(clock.nowNs());
      can::Frame f;
      while (host->receive(f)) {
        if (f.id() == canopen::kEmcyBase + kNode) emcys.push_back(f);
      }
    }
  }
  void sdoWrite(std::uint16_t index, std::uint8_t sub, std::uint32_t value, int bytes) {
    const std::uint8_t cmd = bytes == 1 ? 0x2F : bytes == 2 ? 0x2B : 0x23;
    send(canopen::kSdoRxBase + kNode,
         {cmd, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub,
          static_cast<std::uint8_t>(value), static_cast<std::uint8_t>(value >> 8),
          static_cast<std::uint8_t>(value >> 16), static_cast<std::uint8_t>(value >> 24)});
    ticks(10);
  }
  // NMT operational, CST, shutdown - switch on - enable operation.
  void enable() {
    ticks(10);
    send(canopen::kNmtId, {0x01, kNode});
    ticks(10);
    sdoWrite(canopen::kModesOfOperation, 0, static_cast<std::uint8_t>(canopen::kModeCst), 1);
    for (std::uint16_t cw : {0x06, 0x07, 0x0F}) sdoWrite(canopen::kControlword, 0, cw, 2);
    sdoWrite(canopen::kTargetTorque, 0, 100, 2);
  }
  // One 1 ms control cycle: SYNC (and the controller's heartbeat if asked), then the bus runs.
  void cycle(bool sync = true, bool heartbeat = false) {
    if (sync) send(canopen::kSyncId, {});
    if (heartbeat) send(canopen::kHeartbeatBase + kControllerNode, {0x05});
    ticks(static_cast<int>(can::kNsPerMs / kTick));
  }

  static inline int counter = 0;
  std::string name;
  can::ManualClock clock{can::kNsPerS};
  can::VirtualBusOptions options;
  std::unique_ptr<can::VirtualBusPort> host, drive_port;
  std::unique_ptr<emulators::Cia402DriveEmulator> drive;
  std::vector<can::Frame> emcys;
};

emulators::DriveEmulatorConfig driveConfig() {
  emulators::DriveEmulatorConfig config;
  config.node_id = kNode;
  config.sync_timeout_ns = 20 * can::kNsPerMs;
  config.fault_reaction_ns = 2 * can::kNsPerMs;
  return config;
}

}  // namespace

TEST_CASE(
    "drive emulator: SYNC lost with torque on - torque off and brake and EMCY then Fault without "
    "SYNC",
    "[sim][emulator][master-loss]") {
  HostRig rig(driveConfig());
  rig.enable();
  for (int i = 0; i < 10; ++i) rig.cycle();
  REQUIRE(rig.drive->driveState() == DriveState::kOperationEnabled);
  REQUIRE(rig.drive->appliedTorquePermille() == 100);
  REQUIRE_FALSE(rig.drive->brakeEngaged());
  REQUIRE(rig.emcys.empty());

  // The master dies: no SYNC any more; the bus and the drive's clock go on.
  const std::int64_t last_sync = rig.clock.nowNs() - can::kNsPerMs;
  while (rig.drive->driveState() == DriveState::kOperationEnabled &&
         rig.clock.nowNs() < last_sync + can::kNsPerS) {
    rig.ticks(1);
  }
  const std::int64_t detected = rig.clock.nowNs();
  CHECK(detected - last_sync > 20 * can::kNsPerMs);
  // + the SYNC's wire time (seen one tick after it was sent) + the first tick past 20 ms.
  CHECK(detected - last_sync <= 20 * can::kNsPerMs + 3 * kTick);
  CHECK(rig.drive->appliedTorquePermille() == 0);
  CHECK(rig.drive->brakeEngaged());
  CHECK(rig.drive->commLoss() == emulators::CommLoss::kSync);
  CHECK(rig.drive->commLossAtNs() == detected);

  rig.ticks(20);  // 1 ms: the EMCY is on the wire
  REQUIRE(rig.emcys.size() == 1);
  const can::Frame& emcy = rig.emcys.front();
  CHECK(can::getU16(emcy.data()) == emulators::kEmcySyncLoss);
  CHECK(emcy.data()[2] == 0x11);  // error register: generic + communication
  CHECK(emcy.data()[3] == static_cast<std::uint8_t>(emulators::CommLoss::kSync));

  // The fault reaction ends on the drive's own time, with no SYNC to complete it.
  rig.ticks(static_cast<int>(2 * can::kNsPerMs / kTick));
  CHECK(rig.drive->driveState() == DriveState::kFault);
  CHECK(rig.drive->brakeEngaged());
  CHECK(rig.drive->appliedTorquePermille() == 0);
  rig.ticks(static_cast<int>(100 * can::kNsPerMs / kTick));
  CHECK(rig.emcys.size() == 1);  // one event, not one per poll
}

TEST_CASE("drive emulator: SYNC pauses while torque is off are not a fault",
          "[sim][emulator][master-loss]") {
  HostRig rig(driveConfig());
  rig.ticks(static_cast<int>(200 * can::kNsPerMs / kTick));  // pre-operational, no SYNC
  CHECK(rig.drive->commLoss() == emulators::CommLoss::kNone);
  CHECK(rig.emcys.empty());
  CHECK(rig.drive->brakeEngaged());
}

TEST_CASE("drive emulator: the controller heartbeat lost (0x1016) - torque off and brake and EMCY",
          "[sim][emulator][master-loss]") {
  emulators::DriveEmulatorConfig config = driveConfig();
  config.consumer_heartbeat_node = kControllerNode;
  config.consumer_heartbeat_ms = 30;
  HostRig rig(config);
  rig.enable();
  // SYNC every cycle, the controller's heartbeat every 10 ms.
  for (int i = 0; i < 50; ++i) rig.cycle(true, i % 10 == 0);
  REQUIRE(rig.drive->driveState() == DriveState::kOperationEnabled);
  // The heartbeat stops, SYNC goes on (a controller whose heartbeat task died).
  const std::int64_t last_heartbeat = rig.clock.nowNs() - 10 * can::kNsPerMs;
  int cycles = 0;
  while (rig.drive->driveState() == DriveState::kOperationEnabled && cycles < 1000) {
    rig.cycle(true, false);
    ++cycles;
  }
  CHECK(rig.drive->commLoss() == emulators::CommLoss::kHeartbeat);
  const std::int64_t after = rig.drive->commLossAtNs() - last_heartbeat;
  CHECK(after > 30 * can::kNsPerMs);
  CHECK(after <= 31 * can::kNsPerMs + kTick);
  CHECK(rig.drive->brakeEngaged());
  CHECK(rig.drive->appliedTorquePermille() == 0);
  rig.ticks(20);
  REQUIRE_FALSE(rig.emcys.empty());
  CHECK(can::getU16(rig.emcys.back().data()) == emulators::kEmcyHeartbeatLoss);
  CHECK(rig.emcys.back().data()[3] == static_cast<std::uint8_t>(emulators::CommLoss::kHeartbeat));
}

TEST_CASE("drive emulator: heartbeat consumption starts with the first heartbeat seen",
          "[sim][emulator][master-loss]") {
  emulators::DriveEmulatorConfig config = driveConfig();
  HostRig rig(config);
  rig.enable();
  // Configured by SDO as a master would (node 0x7F, 30 ms), but no heartbeat ever sent.
  rig.sdoWrite(0x1016, 1, (static_cast<std::uint32_t>(kControllerNode) << 16) | 30, 4);
  for (int i = 0; i < 200; ++i) rig.cycle();
  CHECK(rig.drive->driveState() == DriveState::kOperationEnabled);
  CHECK(rig.drive->commLoss() == emulators::CommLoss::kNone);
  CHECK(rig.emcys.empty());
}
