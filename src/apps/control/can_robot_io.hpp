#pragma once
// RobotIo over CAN: one CANopen master per board bus with drives, the ATI F/T driver on its bus,
// all on one clock (the wall clock on hardware, the simulator's shared clock in simulation).
// Start-up (not RT): the bus schedule is checked first (refused above 70% with the figures),
// then every master is brought up (NMT, SDO PDO mapping) to NMT operational. The drives stay
// disabled (brakes on) until enableTorque(): a started controller never moves the arm by itself.
// Cycle (RT): read() drains the buses (TPDOs -> joint q/qdot/tau in SI units, the F/T reply),
// sendTorque() queues the CST torques and sends the RPDOs, the SYNCs and the F/T request.
// drivesEnabled() is true only while every drive is in Operation Enabled AND follows its target
// (statusword bit 12 in CST): a drive that ignores the torque we send leaves the loop open, so
// a reset is not acknowledged and a running loop sees drive_disabled (category-1 stop).
// The F/T sensor is tared only on tareFt(), never on its own (the caller knows when the probe
// is out of contact; this layer does not).
// Shutdown (not RT, after the loop ended with torque off): shutdownCycle() sends NMT Enter
// Pre-operational to every node and runs SYNC cycles until each heartbeat reports it.
// Recording (candump_dir): one candump log per bus, `<dir>/<bus>.log`, from a RecordingPort
// right on the backend port (below the fault injector: the log shows the wire).
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "board/board.hpp"
#include "control/core/robot_io.hpp"
#include "drivers/can/clock.hpp"
#include "drivers/can/fault_injecting_port.hpp"
#include "drivers/can/recording_port.hpp"
#include "drivers/canopen/bus_schedule.hpp"
#include "drivers/canopen/master.hpp"
#include "drivers/ft/ati_netft_can.hpp"

namespace ius::apps {

struct CanRobotIoOptions {
  const can::Clock* clock = nullptr;  // nullptr: CLOCK_MONOTONIC
  std::string bus_prefix;             // virtual buses: prepended to the interface name
  std::string fault_spec;             // non-empty: every port wrapped in a fault injector
  double load_limit_pct = 70.0;
  std::string candump_dir;  // non-empty: record every bus there
};

class CanRobotIo final : public core::RobotIo {
 public:
  // Opens the ports and checks the schedule: throws canopen::BusOverloadError with the figures,
  // std::runtime_error for a port, std::invalid_argument for a bad config.
  CanRobotIo(const board::Board& board, const CanRobotIoOptions& options);
  ~CanRobotIo() override;

  // Not RT. Call repeatedly (every few hundred us of bus time) until kReady or kFailed.
  canopen::StartupStatus startup();
  const std::string& startupError() const { return error_; }

  bool read(ipc::RobotStateSample& state) noexcept override;
  void sendTorque(const std::array<double, 7>& tau) noexcept override;
  // Torque off: the drives leave Operation Enabled (after a category-1 stop's braking phase).
  void disableTorque() noexcept override { torque_off_ = true; }
  void enableTorque() noexcept override;
  bool drivesEnabled() const noexcept override { return drives_enabled_; }
  void tareFt() noexcept override;
  // Not RT: one shutdown cycle at the clock's now; true once every node is pre-operational.
  bool shutdownCycle();
  const can::CandumpRecorder* recorder() const { return recorder_.get(); }
  // Not RT: start from a stored tare (the caller checked its age).
  void setFtTareOffset(const ft::Wrench& offset) {
    if (ft_) ft_->setTareOffset(offset);
  }

  // Times (s, on the I/O clock) the joints / the F/T were last received.
  double nowS() const noexcept override { return static_cast<double>(clock_->nowNs()) * 1e-9; }
  double jointsStampS() const noexcept override { return joints_stamp_s_; }
  double jointsNewestStampS() const noexcept override { return joints_newest_stamp_s_; }
  double ftStampS() const noexcept override { return ft_stamp_s_; }
  bool ftExpected() const noexcept override { return ft_ != nullptr; }
  bool ftValid() const noexcept override;
  bool ftSaturated() const noexcept override;
  std::uint64_t masterEvents() const { return events_.load(std::memory_order_relaxed); }
  const canopen::MasterEventInfo& lastEvent() const { return last_event_; }
  const canopen::BusSchedule& schedule() const { return schedule_; }
  int masterCount() const { return static_cast<int>(masters_.size()); }
  const canopen::Master& master(int i) const { return *masters_[i].master; }
  const ft::AtiNetFtCanDriver* ftDriver() const { return ft_.get(); }
  std::int64_t nowNs() const { return clock_->nowNs(); }

 private:
  struct BusMaster {
    std::unique_ptr<can::Port> port;
    std::unique_ptr<can::RecordingPort> recording;
    std::unique_ptr<can::FaultInjectingPort> faults;
    std::unique_ptr<canopen::Master> master;
    std::vector<int> joints;  // board drive index (= joint index) of each master drive
    bool ft_on_bus = false;
  };
  static void onEvent(void* self, const canopen::MasterEventInfo& info);
  static void onFrame(void* self, const can::Frame& frame, std::int64_t now_ns);

  const board::Board& board_;
  const can::Clock* clock_;
  canopen::BusSchedule schedule_;
  std::unique_ptr<can::CandumpRecorder> recorder_;  // outlives the ports that feed it
  std::vector<BusMaster> masters_;
  std::unique_ptr<can::Port> ft_port_;  // when the F/T has a bus of its own
  std::unique_ptr<can::RecordingPort> ft_recording_;
  std::unique_ptr<can::FaultInjectingPort> ft_faults_;
  std::unique_ptr<ft::AtiNetFtCanDriver> ft_;
  bool ft_own_bus_ = false;
  bool torque_off_ = true;  // until enableTorque()
  bool drives_enabled_ = false;
  bool pre_operational_sent_ = false;
  double joints_stamp_s_ = 0.0;
  double joints_newest_stamp_s_ = 0.0;
  double ft_stamp_s_ = 0.0;
  std::string error_;
  std::atomic<std::uint64_t> events_{0};
  canopen::MasterEventInfo last_event_{};
};

}  // namespace ius::apps
