// can_bus_load_pct_max: the worst-case load of the busiest bus of the board at its control
// rate (the figure start-up checks against 70%). Its peer, measured in the same run:
// can_bus_load_pct_measured_max, the load the virtual buses actually carried while the
// CANopen masters and the F/T driver cycled against the emulators for 1 s of simulated time.
#include <unistd.h>

#include <memory>
#include <string>
#include <vector>

#include "bench/bench_registry.hpp"
#include "drivers/can/virtual_bus.hpp"
#include "drivers/canopen/board_master_config.hpp"
#include "drivers/canopen/bus_schedule.hpp"
#include "drivers/emulators/ati_ft_emulator.hpp"
#include "drivers/emulators/cia402_drive_emulator.hpp"
#include "drivers/ft/ati_netft_can.hpp"

using namespace ius;

IUS_BENCH(can_bus_load) {
  const board::Board& board = context.board;
  const canopen::BusSchedule schedule = canopen::computeBusSchedule(board);
  bench::report("can_bus_load_pct_max", schedule.max_load_pct, "%");

  can::ManualClock clock(can::kNsPerS);
  struct BusRig {
    std::string name;
    std::unique_ptr<can::VirtualBusPort> host;
    std::vector<std::unique_ptr<can::VirtualBusPort>> device_ports;
    std::unique_ptr<canopen::Master> master;
    std::vector<std::unique_ptr<emulators::Cia402DriveEmulator>> drives;
    std::unique_ptr<ft::AtiNetFtCanDriver> ft;
    std::unique_ptr<emulators::AtiFtEmulator> ft_emulator;
  };
  std::vector<BusRig> rigs;
  for (const auto& bus : board.buses) {
    BusRig rig;
    rig.name = "bench_" + bus.interface + "_" + std::to_string(getpid());
    can::VirtualBusPort::unlink(rig.name);
    can::VirtualBusOptions options;
    options.rates = can::BitRates{bus.bitrate, bus.fd ? bus.data_bitrate : 0};
    options.fd = bus.fd;
    options.clock = &clock;
    rig.host = std::make_unique<can::VirtualBusPort>(rig.name, options);
    if (!canopen::drivesOnBus(board, bus.name).empty()) {
      const auto config = canopen::masterConfigForBus(board, bus.name);
      rig.master = std::make_unique<canopen::Master>(*rig.host, config);
      for (int i = 0; i < config.drive_count; ++i) {
        rig.device_ports.push_back(std::make_unique<can::VirtualBusPort>(rig.name, options));
        emulators::DriveEmulatorConfig dc;
        dc.node_id = config.drives[i].node_id;
        dc.rated_torque_mnm =
            static_cast<std::uint32_t>(config.drives[i].units.rated_torque_mnm + 0.5);
        rig.drives.push_back(
            std::make_unique<emulators::Cia402DriveEmulator>(*rig.device_ports.back(), dc));
      }
    }
    if (board.ft && board.ft->bus == bus.name) {
      ft::FtDriverConfig fc;
      fc.base_id = board.ft->base_id;
      fc.counts_per_force = board.ft->counts_per_force;
      fc.counts_per_torque = board.ft->counts_per_torque;
      rig.ft = std::make_unique<ft::AtiNetFtCanDriver>(*rig.host, fc);
      rig.device_ports.push_back(std::make_unique<can::VirtualBusPort>(rig.name, options));
      rig.ft_emulator = std::make_unique<emulators::AtiFtEmulator>(
          *rig.device_ports.back(),
          emulators::FtEmulatorConfig{board.ft->base_id, board.ft->counts_per_force,
                                      board.ft->counts_per_torque});
    }
    rigs.push_back(std::move(rig));
  }
  const std::int64_t period = static_cast<std::int64_t>(1e9 / board.control.rate_hz);
  const std::int64_t tick = 25 * can::kNsPerUs;
  auto pollDevices = [&] {
    for (auto& rig : rigs) {
      for (auto& d : rig.drives) d->poll(clock.nowNs());
      if (rig.ft_emulator) rig.ft_emulator->poll(clock.nowNs());
      rig.host->pump();
    }
  };
  // Bring the drives up (not measured).
  for (int step = 0; step < 40000; ++step) {
    bool all_ready = true;
    for (auto& rig : rigs) {
      if (rig.master)
        all_ready &= rig.master->startup(clock.nowNs()) == canopen::StartupStatus::kReady;
    }
    if (all_ready) break;
    clock.advance(tick);
    pollDevices();
  }
  for (auto& rig : rigs) {
    if (rig.master) rig.master->setGoal(canopen::DriveGoal::kOperationEnabled);
  }
  auto cycle = [&] {
    for (auto& rig : rigs) {
      if (rig.master) {
        rig.master->processInputs(clock.nowNs());
        for (int i = 0; i < rig.master->driveCount(); ++i) rig.master->setTorque(i, 0.5);
        rig.master->sendOutputs(clock.nowNs());
      }
      if (rig.ft) {
        rig.ft->processInputs(clock.nowNs());
        rig.ft->requestSample(clock.nowNs());
      }
    }
    for (std::int64_t t = 0; t < period; t += tick) {
      clock.advance(tick);
      pollDevices();
    }
  };
  for (int i = 0; i < 50; ++i) cycle();
  std::vector<can::BusLoadMeter> meters;
  for (auto& rig : rigs) meters.emplace_back(*rig.host);
  const int cycles = static_cast<int>(board.control.rate_hz);  // 1 s
  for (int i = 0; i < cycles; ++i) cycle();
  double measured_max = 0.0;
  for (auto& meter : meters) measured_max = std::max(measured_max, 100.0 * meter.sample());
  bench::report("can_bus_load_pct_measured_max", measured_max, "%");
  for (auto& rig : rigs) can::VirtualBusPort::unlink(rig.name);
}
