#pragma once
// A CiA 402 servo drive as seen from the bus (device side), for the simulator and the
// conformance tests: NMT slave with boot-up and heartbeat producer (0x1017), an expedited SDO
// server over a small object dictionary (with the CiA 301 abort codes), generic PDO mapping
// (the master's configuration really decides what is sent), synchronous PDOs on SYNC, EMCY,
// and the device-side CiA 402 state machine in CST mode. The plant is outside: it reads the
// commanded torque and writes back position, velocity and torque.
// Losing the master, as a real drive does: no SYNC for sync_timeout_ns while operation is
// enabled, or no heartbeat from the consumed node (0x1016) within its time, is a communication
// fault. The drive then removes the torque and engages the holding brake at once (the fault
// reaction; brakeEngaged()), sends EMCY 0x8130 (CiA 301: life guard or heartbeat error; the
// first manufacturer byte, EMCY byte 3, names the cause: 0x01 SYNC lost, 0x02 heartbeat lost)
// and is in Fault fault_reaction_ns later, SYNC or not. Heartbeat consumption starts with the
// first heartbeat seen from that node (CiA 301), so an unconfigured master cannot trip it.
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
  // Consumer heartbeat time 0x1016:01 at start: the node whose heartbeat is watched and its
  // time (ms). 0 / 0: not configured (the master may still write 0x1016:01 by SDO).
  std::uint8_t consumer_heartbeat_node = 0;
  std::uint16_t consumer_heartbeat_ms = 0;
  // From the fault to the Fault state (torque off and brake engaged meanwhile).
  std::int64_t fault_reaction_ns = 2'000'000;
};

// Why a drive lost its master (EMCY byte 3, the first manufacturer-specific byte).
enum class CommLoss : std::uint8_t { kNone = 0, kSync = 0x01, kHeartbeat = 0x02 };
inline constexpr std::uint16_t kEmcyCommunicationLoss = 0x8130;  // CiA 301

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
  // The holding brake: released only while operation is enabled (the torque is on).
  bool brakeEngaged() const { return state_ != canopen::DriveState::kOperationEnabled; }
  // The first loss of the master this drive detected (cause, bus time), kNone / -1 if none.
  CommLoss commLoss() const { return comm_loss_; }
  std::int64_t commLossAtNs() const { return comm_loss_at_ns_; }
  std::uint16_t lastEmcyCode() const { return last_emcy_code_; }
  std::uint64_t emcysSent() const { return emcys_; }

  // Faults the simulator or a test can raise.
  void raiseFault(std::uint16_t emcy_error_code);  // fault reaction, then fault; EMCY sent
  void abortNextAccess(std::uint16_t index, std::uint8_t sub, std::uint32_t code);  // one SDO abort
  void setSilent(bool silent) { silent_ = silent; }  // sends nothing (a dead node)
  void powerCycle(std::int64_t now_ns);              // reboot: boot-up, pre-operational
  // Encoder faults (the safety-limit harness): the reported position is offset by
  // `counts` (a jump), or frozen at its last value (stuck), or the TPDOs stop while heartbeat
  // and SDO go on (stale feedback).
  void setPositionOffset(std::int32_t counts) { position_offset_ = counts; }
  void setFeedbackFrozen(bool frozen) { feedback_frozen_ = frozen; }
  void setPdoSilent(bool silent) { pdo_silent_ = silent; }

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
  void raiseFault(std::uint16_t emcy_error_code, std::uint8_t error_register, std::uint8_t cause);
  void onCommunicationLoss(CommLoss cause, std::int64_t now_ns);
  void watchMaster(std::int64_t now_ns);
  void applyControl(std::uint16_t controlword);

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
  std::int32_t position_offset_ = 0;
  bool feedback_frozen_ = false;
  bool pdo_silent_ = false;
  bool fault_reaction_ = false;
  std::int64_t fault_reaction_end_ns_ = 0;
  bool consumer_armed_ = false;  // a heartbeat of the consumed node was seen
  std::int64_t consumer_last_ns_ = 0;
  CommLoss comm_loss_ = CommLoss::kNone;
  std::int64_t comm_loss_at_ns_ = -1;
  std::uint16_t last_emcy_code_ = 0;
  std::uint64_t emcys_ = 0;
  std::uint16_t abort_index_ = 0;
  std::uint8_t abort_sub_ = 0;
  std::uint32_t abort_code_ = 0;
  std::uint64_t syncs_ = 0, rpdos_ = 0, sdo_aborts_ = 0;
};

}  // namespace ius::emulators
