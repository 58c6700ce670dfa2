#include "sim/bus_sim/bus_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "drivers/can/virtual_bus.hpp"
#include "drivers/canopen/board_master_config.hpp"
#include "drivers/canopen/board_ports.hpp"

namespace ius::sim {

std::string virtualBusName(const board::Bus& bus, const std::string& prefix) {
  return prefix + bus.interface;
}

namespace {

std::unique_ptr<can::Port> openDevicePort(const board::Board& board, const std::string& bus_name,
                                          const std::string& prefix, const can::Clock& clock) {
  const board::Bus* bus = board.bus(bus_name);
  if (bus == nullptr) throw std::runtime_error("ius-sim: unknown bus '" + bus_name + "'");
  if (bus->driver != board::BusDriver::kVirtual) return canopen::openBusPort(*bus, &clock);
  can::VirtualBusOptions options;
  options.rates = can::BitRates{bus->bitrate, bus->fd ? bus->data_bitrate : 0};
  options.fd = bus->fd;
  options.clock = &clock;
  return std::make_unique<can::VirtualBusPort>(virtualBusName(*bus, prefix), options);
}

}  // namespace

BusSimulator::BusSimulator(const board::Board& board, const can::Clock& clock, SetTime set_time,
                           const BusSimOptions& options)
    : board_(board), clock_(clock), set_time_(std::move(set_time)), options_(options) {
  if (!board.plant) throw std::runtime_error("ius-sim: board '" + board.name + "' has no plant");
  if (options.poll_period_ns <= 0) throw std::runtime_error("ius-sim: poll period must be > 0");
  if (options.sync_loss_periods < 1) {
    throw std::runtime_error("ius-sim: sync_loss_periods " +
                             std::to_string(options.sync_loss_periods) + " is not >= 1");
  }
  if (options.controller_heartbeat_node < 0 || options.controller_heartbeat_node > 127 ||
      options.controller_heartbeat_ms < 0 || options.controller_heartbeat_ms > 0xFFFF) {
    throw std::runtime_error("ius-sim: controller heartbeat node " +
                             std::to_string(options.controller_heartbeat_node) + " / time " +
                             std::to_string(options.controller_heartbeat_ms) +
                             " ms is outside 0..127 / 0..65535");
  }
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / board.control.rate_hz));
  plant_ = std::make_unique<Plant>(board, options.plant);
  plant_->reset(options.start_q);
  plant_->setTissue(options.tissue);
  plant_->setBrakes(true);
  plant_step_ns_ = static_cast<std::int64_t>(std::llround(plant_->timestep() * 1e9));
  next_plant_step_ns_ = clock.nowNs() + plant_step_ns_;

  if (!options.candump_dir.empty())
    recorder_ = std::make_unique<can::CandumpRecorder>(options.candump_dir);
  for (const board::Drive& drive : board.drives) {
    DriveSlot slot;
    slot.port = openDevicePort(board, drive.bus, options.bus_prefix, clock);
    can::Port* port = recorded(drive.bus, *slot.port, slot.recording);
    emulators::DriveEmulatorConfig config;
    config.node_id = static_cast<std::uint8_t>(drive.node_id);
    config.rated_torque_mnm = static_cast<std::uint32_t>(std::llround(drive.rated_torque_mnm));
    config.vendor_id = drive.vendor_id;  // the drive the board expects on this node
    config.product_code = drive.product_code;
    config.sync_timeout_ns = options.sync_loss_periods * period_ns;
    config.consumer_heartbeat_node = static_cast<std::uint8_t>(options.controller_heartbeat_node);
    config.consumer_heartbeat_ms = static_cast<std::uint16_t>(options.controller_heartbeat_ms);
    slot.emulator = std::make_unique<emulators::Cia402DriveEmulator>(*port, config);
    slot.units = canopen::unitsOf(drive);
    drives_.push_back(std::move(slot));
  }
  if (static_cast<int>(drives_.size()) != board::kArmDof) {
    throw std::runtime_error("ius-sim: the board has " + std::to_string(drives_.size()) +
                             " drives, the plant 7 joints");
  }
  if (board.ft) {
    ft_port_ = openDevicePort(board, board.ft->bus, options.bus_prefix, clock);
    emulators::FtEmulatorConfig config;
    config.base_id = board.ft->base_id;
    config.counts_per_force = board.ft->counts_per_force;
    config.counts_per_torque = board.ft->counts_per_torque;
    ft_ = std::make_unique<emulators::AtiFtEmulator>(
        *recorded(board.ft->bus, *ft_port_, ft_recording_), config);
  }
  if (recorder_) recorder_->start();
  publishFeedback();
}

can::Port* BusSimulator::recorded(const std::string& bus, can::Port& port,
                                  std::unique_ptr<can::RecordingPort>& recording) {
  if (!recorder_ ||
      std::find(recorded_buses_.begin(), recorded_buses_.end(), bus) != recorded_buses_.end())
    return &port;
  recorded_buses_.push_back(bus);
  recording = std::make_unique<can::RecordingPort>(port, recorder_->addBus(bus), clock_);
  return recording.get();
}

BusSimulator::~BusSimulator() = default;

bool BusSimulator::allEnabled() const {
  for (const auto& d : drives_) {
    if (d.emulator->brakeEngaged()) return false;
  }
  return true;
}

void BusSimulator::pollAll(std::int64_t now) {
  for (auto& d : drives_) d.emulator->poll(now);
  if (ft_) ft_->poll(now);
}

void BusSimulator::publishFeedback() {
  const PlantState& s = plant_->state();
  for (int i = 0; i < board::kArmDof; ++i) {
    const canopen::DriveUnits& u = drives_[i].units;
    drives_[i].emulator->setFeedback(u.positionCounts(s.q[i]), u.velocityCounts(s.qdot[i]),
                                     u.torquePermille(s.tau_applied[i]));
  }
  if (ft_) {
    std::array<double, 6> load{};
    for (int k = 0; k < 6; ++k) load[k] = s.wrench[k];
    ft_->setLoad(load);
  }
}

void BusSimulator::stepPlant() {
  JointVector tau = JointVector::Zero();
  for (int i = 0; i < board::kArmDof; ++i) {
    tau[i] = drives_[i].units.torqueNm(drives_[i].emulator->appliedTorquePermille());
  }
  // Torque off on any drive (start-up, stop, fault, lost master): the brakes hold the arm.
  const bool brakes = !allEnabled();
  if (brakes && !plant_->brakesEngaged()) brakes_engaged_at_ns_ = clock_.nowNs();
  plant_->setBrakes(brakes);
  plant_->setTorque(tau);
  plant_->step(plant_->timestep());
  publishFeedback();
}

void BusSimulator::advance(std::int64_t duration_ns) {
  const std::int64_t end = clock_.nowNs() + duration_ns;
  std::int64_t now = clock_.nowNs();
  while (now < end) {
    now = std::min(end, std::min(now + options_.poll_period_ns, next_plant_step_ns_));
    set_time_(now);
    pollAll(now);
    if (now >= next_plant_step_ns_) {
      stepPlant();
      next_plant_step_ns_ += plant_step_ns_;
    }
  }
}

}  // namespace ius::sim
