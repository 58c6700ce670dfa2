#pragma once
// A CiA 402 servo drive as seen from the bus (device side), for the simulator and the
// conformance tests, as strict as real drives are: NMT slave with boot-up and heartbeat producer
// (0x1017), an expedited SDO server over a small object dictionary (with the CiA 301 abort
// codes) including the identity 0x1018 (vendor id, product code, revision, serial), generic PDO
// mapping of classic CiA 301 PDOs (at most 8 bytes; the master's configuration really decides
// what is sent), synchronous PDOs on SYNC, EMCY, and the device-side CiA 402 state machine in
// CST mode. The plant is outside: it reads the commanded torque and writes back position,
// velocity and torque.
// CiA 301 / 402 behaviour the master must cope with:
//   - NMT Stopped: only NMT and the heartbeat; no SDO answers, no SYNC processing, no PDO, no EMCY.
//   - TPDOs accept no remote request (frames with RTR are dropped): their COB-ID must keep bit 30
//     set, a write that clears it is aborted (0x06090030).
//   - Statusword bit 12 in CST with operation enabled: 1 while the drive follows the target
//     torque, 0 when it ignores it (setTargetIgnored(): the target is then not applied).
//   - EMCY: the error register carries the class bits of the code (errorRegisterFor); when the
//     error goes away (fault reset, or the lost heartbeat comes back) EMCY 0x0000 "error reset"
//     follows with the remaining error register.
// Losing the master, as a real drive does: no SYNC for sync_timeout_ns while operation is
// enabled (EMCY 0x8100 communication error, manufacturer byte 0x01), or no heartbeat from the
// consumed node (0x1016) within its time (EMCY 0x8130 heartbeat error, byte 0x02). The drive
// then removes the torque and engages the holding brake at once (the fault reaction;
// brakeEngaged()) and is in Fault fault_reaction_ns later, SYNC or not. Heartbeat consumption
// starts with the first heartbeat seen from that node (CiA 301), so an unconfigured master
// cannot trip it.
// Statically allocated; poll() is allocation-free.
#include <array>
#include <cstdint>

#include "drivers/can/can_port.hpp"
#include "drivers/canopen/canopen_ids.hpp"
#include "drivers/canopen/cia402.hpp"

namespace ius::emulators {

// The emulator's own identity (boards/sim names it): not a CiA-assigned vendor id ("IUS\0"), so
// it can never match a real drive's.
inline constexpr std::uint32_t kEmulatorVendorId = 0x49555300;
inline constexpr std::uint32_t kEmulatorProductCode = 0x00000402;

struct DriveEmulatorConfig {
  std::uint8_t node_id = 1;
  std::uint32_t rated_torque_mnm = 1000;     // 0x6076
  std::uint16_t max_torque_permille = 3000;  // 0x6072
  // Identity 0x1018 (what the board's vendor_id / product_code are checked against).
  std::uint32_t vendor_id = kEmulatorVendorId;
  std::uint32_t product_code = kEmulatorProductCode;
  std::uint32_t revision = 0x00010000;
  std::uint32_t serial = 0;
  // While operation is enabled, no SYNC for this long is a communication fault (EMCY 0x8100):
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
inline constexpr std::uint16_t kEmcySyncLoss = canopen::emcy::kCommunication;        // 0x8100
inline constexpr std::uint16_t kEmcyHeartbeatLoss = canopen::emcy::kHeartbeatError;  // 0x8130
// The heartbeat-loss code under its former name (tests/sim still use it).
inline constexpr std::uint16_t kEmcyCommunicationLoss = kEmcyHeartbeatLoss;
// The code a loss is reported with.
constexpr std::uint16_t emcyCodeFor(CommLoss cause) {
  return cause == CommLoss::kSync ? kEmcySyncLoss : kEmcyHeartbeatLoss;
}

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
  std::uint16_t lastEmcyCode() const { return last_emcy_code_; }  // 0 after an error reset
  // An error reported by EMCY and not yet reset by EMCY 0x0000.
  bool errorActive() const { return error_active_; }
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
  // The drive ignores the target torque (statusword bit 12 = 0, nothing applied): e.g. a local
  // limit or hand mode that took over.
  void setTargetIgnored(bool ignored) { target_ignored_ = ignored; }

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
  void raiseFault(std::uint16_t emcy_error_code, std::uint8_t cause);
  void sendEmcy(std::uint16_t code, std::uint8_t cause);
  void resetError();
  bool followsTarget();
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
  bool target_ignored_ = false;
  bool error_active_ = false;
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
