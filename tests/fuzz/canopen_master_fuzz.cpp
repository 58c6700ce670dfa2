// Fuzz target: the CANopen master's dispatch of arbitrary frames (canopen/master.hpp) through
// start-up and the cycle. Two CiA 402 drive emulators answer the master on an in-memory bus, so
// start-up can complete and the cycle runs; the fuzz input interleaves foreign frames with time:
//   byte 0: bit 0 the ports accept CAN FD frames (the layout is classic CiA 301 either way),
//   bit 1 the port reports bus-off from the middle of the input;
//   then records: op < 0x80: run (op % 16) + 1 cycles of 1 ms (startup() until ready, then
//   cycle()); op >= 0x80: one frame (fuzz::readFrame) delivered to the master.
// Oracle: no crash, no UB, no exception after construction; feedback stays finite; the drive
// index of every safety event is -1 or a configured drive.
#include <cmath>
#include <cstdlib>
#include <memory>

#include "drivers/canopen/master.hpp"
#include "drivers/emulators/cia402_drive_emulator.hpp"
#include "fuzz_support.hpp"

using namespace ius;
using namespace ius::canopen;

namespace {

constexpr int kDrives = 2;

void onEvent(void* user, const MasterEventInfo& info) {
  if (info.drive < -1 || info.drive >= kDrives) std::abort();
  ++*static_cast<int*>(user);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::ByteReader in(data, size);
  const std::uint8_t options = in.u8();
  const bool fd = (options & 1u) != 0;
  const bool bus_off_later = (options & 2u) != 0;

  fuzz::QueuePort master_port(fd);
  fuzz::QueuePort drive_ports[kDrives] = {fuzz::QueuePort(fd), fuzz::QueuePort(fd)};
  MasterConfig config;
  config.drive_count = kDrives;
  std::unique_ptr<emulators::Cia402DriveEmulator> drives[kDrives];
  for (int i = 0; i < kDrives; ++i) {
    master_port.connect(&drive_ports[i]);
    drive_ports[i].connect(&master_port);
    config.drives[i].node_id = static_cast<std::uint8_t>(i + 1);
    config.drives[i].units.gear_ratio = 100;
    config.drives[i].units.encoder_counts_per_rev = 16384;
    config.drives[i].units.rated_torque_mnm = 870;
    config.drives[i].vendor_id = emulators::kEmulatorVendorId;
    config.drives[i].product_code = emulators::kEmulatorProductCode;
    emulators::DriveEmulatorConfig emulator;
    emulator.node_id = static_cast<std::uint8_t>(i + 1);
    emulator.rated_torque_mnm = 870;
    drives[i] = std::make_unique<emulators::Cia402DriveEmulator>(drive_ports[i], emulator);
  }
  Master master(master_port, config);
  int events = 0;
  master.setSafeStateCallback(&onEvent, &events);

  std::int64_t now = 0;
  bool ready = false;
  const auto run = [&](int cycles) {
    for (int c = 0; c < cycles; ++c) {
      for (auto& drive : drives) drive->poll(now);
      if (!ready) {
        const StartupStatus status = master.startup(now);
        if (status == StartupStatus::kFailed && master.startupError()[0] == '\0') std::abort();
        ready = status == StartupStatus::kReady;
        if (ready) master.setGoal(DriveGoal::kOperationEnabled);
      } else {
        master.setTorque(0, 1.0);
        master.setTorque(1, -1.0);
        master.cycle(now);
        for (int d = 0; d < kDrives; ++d) {
          const JointFeedback& feedback = master.feedback(d);
          if (!std::isfinite(feedback.position_rad) || !std::isfinite(feedback.velocity_rad_s) ||
              !std::isfinite(feedback.torque_nm)) {
            std::abort();
          }
        }
      }
      now += 1'000'000;
    }
  };

  const std::size_t half = in.remaining() / 2;
  while (!in.empty()) {
    if (bus_off_later && in.remaining() <= half) master_port.setState(can::BusState::kBusOff);
    const std::uint8_t op = in.u8();
    if (op < 0x80) {
      run(op % 16 + 1);
    } else {
      master_port.inject(fuzz::readFrame(in));
    }
  }
  run(8);
  return 0;
}
