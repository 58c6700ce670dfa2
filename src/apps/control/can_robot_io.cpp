#include "apps/control/can_robot_io.hpp"

#include <algorithm>
#include <stdexcept>

#include "drivers/can/virtual_bus.hpp"
#include "drivers/canopen/board_master_config.hpp"
#include "drivers/canopen/board_ports.hpp"

namespace ius::apps {

namespace {

std::unique_ptr<can::Port> openPort(const board::Bus& bus, const CanRobotIoOptions& options,
                                    const can::Clock* clock) {
  if (bus.driver != board::BusDriver::kVirtual || options.bus_prefix.empty()) {
    return canopen::openBusPort(bus, clock);
  }
  can::VirtualBusOptions vb;
  vb.rates = can::BitRates{bus.bitrate, bus.fd ? bus.data_bitrate : 0};
  vb.fd = bus.fd;
  vb.clock = clock;
  return std::make_unique<can::VirtualBusPort>(options.bus_prefix + bus.interface, vb);
}

ft::FtDriverConfig ftConfig(const board::ForceTorqueSensor& sensor) {
  ft::FtDriverConfig config;
  config.base_id = sensor.base_id;
  config.counts_per_force = sensor.counts_per_force;
  config.counts_per_torque = sensor.counts_per_torque;
  config.force_range_n = sensor.force_range_n;
  config.torque_range_nm = sensor.torque_range_nm;
  return config;
}

}  // namespace

CanRobotIo::CanRobotIo(const board::Board& board, const CanRobotIoOptions& options)
    : board_(board),
      clock_(options.clock ? options.clock : &can::MonotonicClock::instance()),
      schedule_(canopen::computeBusSchedule(board)) {
  canopen::requireFeasibleSchedule(schedule_, options.load_limit_pct);
  if (!options.candump_dir.empty()) {
    // Monotonic stamps become wall-clock times; a simulated clock stays simulated time.
    recorder_ = std::make_unique<can::CandumpRecorder>(
        options.candump_dir, options.clock ? 0 : can::CandumpRecorder::monotonicToEpochNs());
  }
  for (const board::Bus& bus : board.buses) {
    const std::vector<int> joints = canopen::drivesOnBus(board, bus.name);
    const bool ft_here = board.ft && board.ft->bus == bus.name;
    if (joints.empty()) continue;
    BusMaster m;
    m.port = openPort(bus, options, clock_);
    can::Port* port = m.port.get();
    if (recorder_) {
      m.recording =
          std::make_unique<can::RecordingPort>(*port, recorder_->addBus(bus.name), *clock_);
      port = m.recording.get();
    }
    if (!options.fault_spec.empty()) {
      m.faults = std::make_unique<can::FaultInjectingPort>(*port, options.fault_spec, *clock_);
      port = m.faults.get();
    }
    m.master =
        std::make_unique<canopen::Master>(*port, canopen::masterConfigForBus(board, bus.name));
    m.joints = joints;
    m.ft_on_bus = ft_here;
    if (ft_here) ft_ = std::make_unique<ft::AtiNetFtCanDriver>(*port, ftConfig(*board.ft));
    masters_.push_back(std::move(m));
  }
  for (auto& m : masters_) {
    m.master->setSafeStateCallback(&CanRobotIo::onEvent, this);
    if (m.ft_on_bus) m.master->setFrameListener(&CanRobotIo::onFrame, this);
  }
  if (board.ft && !ft_) {
    const board::Bus* bus = board.bus(board.ft->bus);
    if (bus == nullptr)
      throw std::invalid_argument("F/T sensor bus '" + board.ft->bus + "' unknown");
    ft_port_ = openPort(*bus, options, clock_);
    can::Port* port = ft_port_.get();
    if (recorder_) {
      ft_recording_ =
          std::make_unique<can::RecordingPort>(*port, recorder_->addBus(bus->name), *clock_);
      port = ft_recording_.get();
    }
    if (!options.fault_spec.empty()) {
      ft_faults_ = std::make_unique<can::FaultInjectingPort>(*port, options.fault_spec, *clock_);
      port = ft_faults_.get();
    }
    ft_ = std::make_unique<ft::AtiNetFtCanDriver>(*port, ftConfig(*board.ft));
    ft_own_bus_ = true;
  }
  if (recorder_) recorder_->start();
}

CanRobotIo::~CanRobotIo() = default;

void CanRobotIo::onEvent(void* self, const canopen::MasterEventInfo& info) {
  auto* io = static_cast<CanRobotIo*>(self);
  io->last_event_ = info;
  io->events_.fetch_add(1, std::memory_order_relaxed);
}

void CanRobotIo::onFrame(void* self, const can::Frame& frame, std::int64_t now_ns) {
  auto* io = static_cast<CanRobotIo*>(self);
  io->ft_->onFrame(frame, now_ns);
}

canopen::StartupStatus CanRobotIo::startup() {
  const std::int64_t now = clock_->nowNs();
  bool all_ready = true;
  for (auto& m : masters_) {
    const canopen::StartupStatus s = m.master->startup(now);
    if (s == canopen::StartupStatus::kFailed) {
      error_ = std::string("bus ") + m.port->name() + ": " + m.master->startupError();
      return s;
    }
    all_ready = all_ready && s == canopen::StartupStatus::kReady;
  }
  if (ft_own_bus_) ft_->processInputs(now);
  if (!all_ready) return canopen::StartupStatus::kInProgress;
  // NMT operational: from now on the cycle runs. The drives stay disabled until the operator's
  // reset calls enableTorque().
  return canopen::StartupStatus::kReady;
}

void CanRobotIo::enableTorque() noexcept {
  torque_off_ = false;
  for (auto& m : masters_) {
    m.master->requestFaultReset(-1);  // a drive in Fault needs the reset edge first
    m.master->setGoal(canopen::DriveGoal::kOperationEnabled);
  }
}

void CanRobotIo::tareFt() noexcept {
  if (ft_) ft_->tare();
}

bool CanRobotIo::ftValid() const noexcept {
  return ft_ && ft_->reading().valid && !ft_->reading().stale && !ft_->reading().saturated;
}

bool CanRobotIo::ftSaturated() const noexcept {
  return ft_ && ft_->reading().valid && !ft_->reading().stale && ft_->reading().saturated;
}

bool CanRobotIo::read(ipc::RobotStateSample& state) noexcept {
  const std::int64_t now = clock_->nowNs();
  bool ok = true;
  bool enabled = true;
  std::int64_t oldest = now;
  std::int64_t newest = 0;
  for (auto& m : masters_) {
    m.master->processInputs(now);
    for (int d = 0; d < m.master->driveCount(); ++d) {
      const canopen::JointFeedback& f = m.master->feedback(d);
      const int j = m.joints[d];
      state.q[j] = f.position_rad;
      state.qdot[j] = f.velocity_rad_s;
      state.tau_measured[j] = f.torque_nm;
      oldest = std::min(oldest, f.stamp_ns);
      newest = std::max(newest, f.stamp_ns);
      // Reporting: feedback received and the node alive, whatever its CiA 402 state.
      ok = ok && f.stamp_ns > 0 && !m.master->heartbeatLost(d);
      // Closed only through drives that apply what we send (bit 12; CiA 402 CST).
      enabled = enabled && f.target_followed;
    }
  }
  drives_enabled_ = enabled && !masters_.empty();
  joints_stamp_s_ = static_cast<double>(oldest) * 1e-9;
  joints_newest_stamp_s_ = static_cast<double>(newest) * 1e-9;
  if (ft_) {
    if (ft_own_bus_) ft_->processInputs(now);
    ft_->updateStale(now);
    const ft::FtReading& r = ft_->reading();
    for (int k = 0; k < 6; ++k) state.wrench[k] = ft_->reading().wrench[k];
    ft_stamp_s_ = static_cast<double>(r.stamp_ns) * 1e-9;
  }
  return ok;
}

void CanRobotIo::sendTorque(const std::array<double, 7>& tau) noexcept {
  const std::int64_t now = clock_->nowNs();
  for (auto& m : masters_) {
    if (torque_off_) m.master->setGoal(canopen::DriveGoal::kDisabled);
    for (int d = 0; d < m.master->driveCount(); ++d) {
      m.master->setTorque(d, torque_off_ ? 0.0 : tau[m.joints[d]]);
    }
    m.master->sendOutputs(now);
  }
  if (ft_) ft_->requestSample(now);
}

bool CanRobotIo::shutdownCycle() {
  const std::int64_t now = clock_->nowNs();
  bool all = true;
  for (auto& m : masters_) {
    m.master->processInputs(now);
    all = all && m.master->allInNmtState(canopen::NmtState::kPreOperational);
  }
  for (auto& m : masters_) {
    m.master->setGoal(canopen::DriveGoal::kDisabled);
    for (int d = 0; d < m.master->driveCount(); ++d) m.master->setTorque(d, 0.0);
    if (!pre_operational_sent_) m.master->commandNmt(canopen::NmtCommand::kPreOperational);
    m.master->sendOutputs(now);
  }
  pre_operational_sent_ = true;
  if (ft_own_bus_) ft_->processInputs(now);
  return all;
}

}  // namespace ius::apps
