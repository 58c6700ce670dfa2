#pragma once
// CANopen master for the drives on one bus, statically allocated (no heap after construction).
//
// Start-up (not RT; call startup() repeatedly until it returns kReady or kFailed):
//   NMT reset communication -> wait for each node's boot-up -> read the identity 0x1018:01/02
//   and refuse a node whose vendor id or product code is not the board's (a wrong drive on a
//   node id) -> configure the classic CiA 301 PDO layout (pdo_layout.hpp), CST mode and the
//   heartbeat producer with expedited SDO downloads (aborts and timeouts fail start-up with a
//   message naming node, object and abort code) -> read back the rated torque 0x6076 and compare
//   it with the board -> NMT start -> wait for heartbeat "operational".
// Cycle (RT; processInputs, then the controller, then sendOutputs):
//   processInputs: drains the port; TPDOs -> joint feedback in SI units; heartbeats (consumer
//     with timeout); EMCY (and its error reset 0x0000); detects missed feedback, drive faults,
//     node state changes, bus-off, and a drive in Operation Enabled that ignores its target
//     (statusword bit 12 = 0 in CST: followsTarget() is false at once, kTargetIgnored after
//     target_ignored_max cycles).
//   sendOutputs: per drive one RPDO1 (controlword from the CiA 402 state machine towards the goal,
//     CST torque in per-mille of rated torque), then the SYNC.
// Shutdown: commandNmt(kPreOperational) after torque is off (the category-1 stop's end): every
//   node is sent NMT Enter Pre-operational, RPDOs stop (SYNC goes on), and the heartbeats are
//   expected to report 0x7F from then on (no kNodeStateChanged for the commanded state).
// Safety events go to a callback (called on the RT thread, once per occurrence).
#include <array>
#include <cstdint>

#include "drivers/can/can_port.hpp"
#include "drivers/canopen/canopen_ids.hpp"
#include "drivers/canopen/cia402.hpp"
#include "drivers/canopen/drive_units.hpp"
#include "drivers/canopen/pdo_layout.hpp"
#include "drivers/canopen/sdo.hpp"

namespace ius::canopen {

inline constexpr int kMaxDrivesPerBus = 8;

struct MasterDriveConfig {
  std::uint8_t node_id = 0;
  DriveUnits units;
  // The identity 0x1018 the node must report (CiA 301; the board's vendor_id / product_code).
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;
};

struct MasterConfig {
  std::array<MasterDriveConfig, kMaxDrivesPerBus> drives{};
  int drive_count = 0;
  std::uint16_t heartbeat_producer_ms = 10;
  std::int64_t heartbeat_timeout_ns = 45'000'000;  // 4 producer periods lost in a row
  std::int64_t sdo_timeout_ns = 50'000'000;
  int sdo_retries = 3;                      // resends after a timeout (writes are idempotent)
  std::int64_t nmt_retry_ns = 100'000'000;  // NMT reset/start resent until the node answers
  std::int64_t boot_timeout_ns = 1'000'000'000;
  std::uint32_t feedback_missed_max = 20;  // consecutive cycles without TPDO1 -> kFeedbackLost
  bool verify_rated_torque = true;
  std::uint32_t target_ignored_max = 3;  // cycles enabled with bit 12 = 0 -> kTargetIgnored
};

enum class MasterEvent : std::uint8_t {
  kHeartbeatLost,     // no heartbeat within heartbeat_timeout_ns
  kNodeStateChanged,  // a started node reported a state other than operational (detail = state)
  kEmergency,         // EMCY with a non-zero error code (detail = error code)
  kDriveFault,        // statusword says fault / fault reaction (detail = statusword)
  kFeedbackLost,      // feedback_missed_max consecutive cycles without TPDO1
  kBusOff,            // the port went bus-off
  kTargetIgnored,     // enabled in CST but statusword bit 12 = 0 (detail = statusword)
};
const char* masterEventName(MasterEvent event);

struct MasterEventInfo {
  MasterEvent event;
  int drive;  // index in the config; -1 for the bus
  std::uint32_t detail;
  std::int64_t time_ns;
};
using SafeStateCallback = void (*)(void* user, const MasterEventInfo& info);
// Frames on the bus that are not the master's (e.g. an F/T sensor sharing the bus).
using FrameListener = void (*)(void* user, const can::Frame& frame, std::int64_t now_ns);

enum class StartupStatus { kInProgress, kReady, kFailed };

struct JointFeedback {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_nm = 0.0;
  DriveSample raw;  // drive units as received
  DriveState state = DriveState::kUnknown;
  bool target_followed = false;  // Operation Enabled and statusword bit 12 set (CST)
  std::int64_t stamp_ns = 0;     // receive time of the last TPDO1
  bool fresh = false;            // TPDO1 arrived since the last SYNC
  std::uint32_t consecutive_missed = 0;
  std::uint64_t missed_total = 0;
};

struct EmergencyRecord {
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> manufacturer{};
  std::int64_t time_ns = 0;
  std::uint32_t count = 0;
  bool active = false;  // the last EMCY was an error, not the error reset 0x0000
};

struct MasterStatistics {
  std::uint64_t cycles = 0;
  std::uint64_t syncs_sent = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t unexpected_frames = 0;
  std::uint64_t events = 0;
};

class Master {
 public:
  // Throws std::invalid_argument for a bad config (count, node ids, units). Not RT.
  Master(can::Port& port, const MasterConfig& config);

  void setSafeStateCallback(SafeStateCallback callback, void* user);
  void setFrameListener(FrameListener listener, void* user);

  StartupStatus startup(std::int64_t now_ns);
  const char* startupError() const { return error_.data(); }

  void processInputs(std::int64_t now_ns);
  void setTorque(int drive, double joint_torque_nm);
  void setGoal(DriveGoal goal);
  void setGoal(int drive, DriveGoal goal);
  void requestFaultReset(int drive);  // -1: every drive
  // Sends the NMT command to every node now and expects the state it leads to from then on;
  // RPDOs are sent only while the nodes are commanded operational. Not RT-critical (a few
  // frames), allocation-free.
  void commandNmt(NmtCommand command);
  void sendOutputs(std::int64_t now_ns);
  void cycle(std::int64_t now_ns) {
    processInputs(now_ns);
    sendOutputs(now_ns);
  }

  int driveCount() const { return config_.drive_count; }
  const JointFeedback& feedback(int drive) const { return nodes_[drive].feedback; }
  bool allOperationEnabled() const;
  // Operation Enabled and following the target (bit 12): the loop is closed through the drive.
  bool followsTarget(int drive) const { return nodes_[drive].feedback.target_followed; }
  // Every node's last heartbeat reported `state`.
  bool allInNmtState(NmtState state) const;
  NmtState nmtState(int drive) const { return nodes_[drive].nmt; }
  const EmergencyRecord& lastEmergency(int drive) const { return nodes_[drive].emcy; }
  bool heartbeatLost(int drive) const { return nodes_[drive].heartbeat_lost; }
  std::int64_t lastHeartbeatNs(int drive) const { return nodes_[drive].last_heartbeat_ns; }
  std::int16_t commandedPermille(int drive) const { return nodes_[drive].command.target_torque; }
  const MasterStatistics& statistics() const { return stats_; }
  const MasterConfig& config() const { return config_; }

 private:
  enum class Phase : std::uint8_t {
    kReset,
    kWaitBoot,
    kIdentity,
    kConfigure,
    kVerifyRated,
    kStart,
    kWaitOperational,
    kDone
  };

  struct Node {
    MasterDriveConfig config;
    Phase phase = Phase::kReset;
    std::int64_t phase_since_ns = 0;
    SdoClient sdo;
    ConfigSequence writes;
    int write_index = 0;
    bool sdo_sent = false;
    int retries = 0;
    std::int64_t nmt_sent_ns = 0;
    bool booted = false;
    NmtState nmt = NmtState::kUnknown;
    std::int64_t last_heartbeat_ns = 0;
    bool heartbeat_lost = false;
    bool state_event = false;
    bool fault_event = false;
    bool feedback_event = false;
    bool target_event = false;
    std::uint32_t target_ignored_cycles = 0;
    std::uint8_t identity_sub = 0;
    bool tpdo1_seen = false;
    EmergencyRecord emcy;
    JointFeedback feedback;
    DriveSample sample;
    DriveCommand command;
    double torque_request_nm = 0.0;
    DriveGoal goal = DriveGoal::kDisabled;
    bool fault_reset = false;
  };

  void send(const can::Frame& frame);
  void dispatch(const can::Frame& frame, std::int64_t now_ns);
  void drain(std::int64_t now_ns);
  void raise(MasterEvent event, int drive, std::uint32_t detail, std::int64_t now_ns);
  bool stepStartup(int drive, std::int64_t now_ns);
  bool stepIdentity(int drive, std::int64_t now_ns);
  SdoStatus pollUpload(Node& node, std::uint16_t index, std::uint8_t sub, std::int64_t now_ns);
  void fail(int drive, const char* format, ...);

  can::Port& port_;
  MasterConfig config_;
  std::array<Node, kMaxDrivesPerBus> nodes_{};
  std::array<std::int8_t, 128> node_to_drive_{};
  FrameListener listener_ = nullptr;
  void* listener_user_ = nullptr;
  SafeStateCallback callback_ = nullptr;
  void* callback_user_ = nullptr;
  bool failed_ = false;
  bool started_ = false;
  bool sync_outstanding_ = false;
  bool bus_off_event_ = false;
  NmtState expected_nmt_ = NmtState::kOperational;  // what a started node should report
  bool send_rpdos_ = true;
  std::array<char, 256> error_{};
  MasterStatistics stats_;
};

}  // namespace ius::canopen
