#pragma once
// A CiA 402 servo drive as seen from the bus (device side), for the simulator and the
// conformance tests: NMT slave with boot-up and heartbeat producer (0x1017), an expedited SDO
// server over a small object dictionary (with the CiA 301 abort codes), generic PDO mapping
// (the master's configuration really decides what is sent), synchronous PDOs on SYNC, EMCY,
// and the device-side CiA 402 state machine in CST mode. The plant is outside: it reads the
// commanded torque and writes back position, velocity and torque.
// Statically allocated; poll() is allocation-free.
#include <array>
#include <cstdint>

#include "drivers/can/can_port.hpp"
#include "drivers/canopen/canopen_ids.hpp"
#include "drivers/canopen/cia402.hpp"

namespace ius::emulators {

struct DriveEmulatorConfig {
  std::uint8_t node_id = 1;
  std::uint32_t rated_torque_mnm = 1000;     // 0x6076
  std::uint16_t max_torque_permille = 3000;  // 0x6072
  bool fd = false;                           // send PDOs as CAN FD frames (bit-rate switch)
  // While operation is enabled, no SYNC for this long is a communication fault (EMCY 0x8130):
  // the drive removes torque if the master dies. 0 disables the watchdog.
  std::int64_t sync_timeout_ns = 50'000'000;
};

class Cia402DriveEmulator {
 public:
  Cia402DriveEmulator(can::Port& port, const DriveEmulatorConfig& config);

  // Handles received frames and produces heartbeats. Call often (at least every 100 us of bus
  // time).
  void poll(std::int64_t now_ns);

  // Plant side.
  void setFeedback(std::int32_t position_counts, std::int32_t velocity_counts_per_s,
                   std::int16_t torque_permille);
  // The torque the drive applies: the target torque 0x6071 clamped to 0x6072 while operation is
  // enabled, else 0 (quick stop, disabled and fault all remove the torque command).
  std::int16_t appliedTorquePermille() const;
  canopen::DriveState driveState() const { return state_; }
  canopen::NmtState nmtState() const { return nmt_; }
  std::uint16_t controlword() const { return controlword_; }

  // Faults the simulator or a test can raise.
  void raiseFault(std::uint16_t emcy_error_code);  // fault reaction, then fault; EMCY sent
  void abortNextAccess(std::uint16_t index, std::uint8_t sub, std::uint32_t code);  // one SDO abort
  void setSilent(bool silent) { silent_ = silent; }  // sends nothing (a dead node)
  void powerCycle(std::int64_t now_ns);              // reboot: boot-up, pre-operational

  std::uint64_t syncsSeen() const { return syncs_; }
  std::uint64_t rpdosApplied() const { return rpdos_; }
  std::uint64_t sdoAborts() const { return sdo_aborts_; }

 private:
  enum Access : std::uint8_t { kRo, kRw };
  struct Entry {
    std::uint16_t index;
    std::uint8_t sub;
    std::uint8_t size;  // bytes
    Access access;
    bool mappable;
    std::uint32_t value;
  };
  static constexpr int kMaxEntries = 80;

  void reset(bool communication_only);
  void add(std::uint16_t index, std::uint8_t sub, std::uint8_t size, Access access, bool mappable,
           std::uint32_t value);
  Entry* find(std::uint16_t index, std::uint8_t sub);
  bool indexExists(std::uint16_t index) const;
  std::uint32_t get(std::uint16_t index, std::uint8_t sub);
  void set(std::uint16_t index, std::uint8_t sub, std::uint32_t value);
  void send(const can::Frame& frame);
  void onNmt(const can::Frame& frame, std::int64_t now_ns);
  void onSdo(const can::Frame& frame);
  std::uint32_t checkWrite(Entry& entry, std::uint32_t value);
  void onSync();
  void sendTpdo(int pdo);
  void syncStatusword();

  can::Port& port_;
  DriveEmulatorConfig config_;
  std::array<Entry, kMaxEntries> entries_{};
  int entry_count_ = 0;
  canopen::NmtState nmt_ = canopen::NmtState::kBootUp;
  canopen::DriveState state_ = canopen::DriveState::kNotReadyToSwitchOn;
  std::uint16_t controlword_ = 0;
  bool boot_pending_ = true;
  std::int64_t next_heartbeat_ns_ = 0;
  std::int64_t last_sync_ns_ = 0;
  std::int64_t now_ns_ = 0;
  std::array<std::uint8_t, 64> rpdo_data_{};
  bool rpdo_pending_ = false;
  bool silent_ = false;
  bool fault_reaction_ = false;
  std::uint16_t abort_index_ = 0;
  std::uint8_t abort_sub_ = 0;
  std::uint32_t abort_code_ = 0;
  std::uint64_t syncs_ = 0, rpdos_ = 0, sdo_aborts_ = 0;
};

}  // namespace ius::emulators
