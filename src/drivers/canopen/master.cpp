#include "drivers/canopen/master.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace ius::canopen {

const char* masterEventName(MasterEvent event) {
  switch (event) {
    case MasterEvent::kHeartbeatLost:
      return "heartbeat lost";
    case MasterEvent::kNodeStateChanged:
      return "node state changed";
    case MasterEvent::kEmergency:
      return "emergency";
    case MasterEvent::kDriveFault:
      return "drive fault";
    case MasterEvent::kFeedbackLost:
      return "feedback lost";
    case MasterEvent::kBusOff:
      return "bus off";
    case MasterEvent::kTargetIgnored:
      return "target ignored";
  }
  return "unknown";
}

Master::Master(can::Port& port, const MasterConfig& config) : port_(port), config_(config) {
  if (config.drive_count < 1 || config.drive_count > kMaxDrivesPerBus) {
    throw std::invalid_argument("CANopen master on '" + std::string(port.name()) +
                                "': drive_count = " + std::to_string(config.drive_count) +
                                ": expected 1.." + std::to_string(kMaxDrivesPerBus));
  }
  node_to_drive_.fill(-1);
  for (int i = 0; i < config.drive_count; ++i) {
    const auto& d = config.drives[i];
    const std::string where =
        "CANopen master on '" + std::string(port.name()) + "': drive " + std::to_string(i);
    if (d.node_id < 1 || d.node_id > 127)
      throw std::invalid_argument(where + ": node_id = " + std::to_string(d.node_id) +
                                  ": expected 1..127");
    if (node_to_drive_[d.node_id] >= 0)
      throw std::invalid_argument(where + ": node_id " + std::to_string(d.node_id) +
                                  " is used twice");
    if (!(d.units.gear_ratio > 0) || !(d.units.encoder_counts_per_rev > 0) ||
        !(d.units.rated_torque_mnm > 0) || (d.units.direction != 1 && d.units.direction != -1)) {
      throw std::invalid_argument(where +
                                  ": units need gear_ratio, encoder_counts_per_rev, "
                                  "rated_torque_mnm > 0 and direction +-1");
    }
    node_to_drive_[d.node_id] = static_cast<std::int8_t>(i);
    nodes_[i].config = d;
    nodes_[i].sdo = SdoClient(d.node_id, config.sdo_timeout_ns);
    nodes_[i].writes = configurationWrites(d.node_id, config.heartbeat_producer_ms);
  }
}

void Master::setSafeStateCallback(SafeStateCallback callback, void* user) {
  callback_ = callback;
  callback_user_ = user;
}

void Master::setFrameListener(FrameListener listener, void* user) {
  listener_ = listener;
  listener_user_ = user;
}

void Master::send(const can::Frame& frame) {
  if (port_.send(frame) != can::SendStatus::kOk) ++stats_.send_failures;
}

void Master::raise(MasterEvent event, int drive, std::uint32_t detail, std::int64_t now_ns) {
  ++stats_.events;
  if (callback_) callback_(callback_user_, MasterEventInfo{event, drive, detail, now_ns});
}

void Master::fail(int drive, const char* format, ...) {
  failed_ = true;
  int n = std::snprintf(error_.data(), error_.size(), "bus '%s' node %d: ", port_.name(),
                        drive >= 0 ? nodes_[drive].config.node_id : 0);
  if (n < 0) n = 0;
  va_list args;
  va_start(args, format);
  std::vsnprintf(error_.data() + n, error_.size() - static_cast<std::size_t>(n), format, args);
  va_end(args);
}

void Master::dispatch(const can::Frame& frame, std::int64_t now_ns) {
  ++stats_.frames_received;
  if (frame.isError() || frame.isExtended() || frame.isRemote()) {
    if (!frame.isError()) ++stats_.unexpected_frames;
    return;
  }
  const std::uint32_t id = frame.id();
  const std::uint32_t function = id & 0x780;
  const std::uint32_t node_id = id & 0x7F;
  const int drive = node_id < 128 ? node_to_drive_[node_id] : -1;
  if (drive < 0 || id == kSyncId) {
    if (listener_)
      listener_(listener_user_, frame, now_ns);
    else if (id != kSyncId)
      ++stats_.unexpected_frames;
    return;
  }
  Node& node = nodes_[drive];
  const std::uint8_t* d = frame.data();
  if (function == kHeartbeatBase && frame.size() >= 1) {
    node.nmt = static_cast<NmtState>(d[0] & 0x7F);
    node.last_heartbeat_ns = now_ns;
    if (node.nmt == NmtState::kBootUp) node.booted = true;
    if (node.phase == Phase::kDone) {
      if (node.nmt != expected_nmt_ && !node.state_event) {
        node.state_event = true;
        raise(MasterEvent::kNodeStateChanged, drive, d[0], now_ns);
      }
    }
  } else if (function == kEmcyBase && frame.size() >= 3) {
    node.emcy.error_code = can::getU16(d);
    node.emcy.error_register = d[2];
    for (int i = 0; i < 5; ++i) node.emcy.manufacturer[i] = frame.size() > 3 + i ? d[3 + i] : 0;
    node.emcy.time_ns = now_ns;
    node.emcy.active = node.emcy.error_code != emcy::kErrorReset;
    ++node.emcy.count;
    if (node.emcy.error_code != 0)
      raise(MasterEvent::kEmergency, drive, node.emcy.error_code, now_ns);
  } else if (function == kTpdoBase[0]) {
    if (unpackTpdo1(frame, node.sample)) {
      node.tpdo1_seen = true;
      node.feedback.stamp_ns = frame.timestamp_ns != 0 ? frame.timestamp_ns : now_ns;
    } else {
      ++stats_.unexpected_frames;
    }
  } else if (function == kTpdoBase[1]) {
    if (!unpackTpdo2(frame, node.sample)) ++stats_.unexpected_frames;
  } else if (function == kSdoTxBase) {
    node.sdo.onFrame(frame);
  } else if (id != kSdoRxBase + node_id && function != kRpdoBase[0]) {
    ++stats_.unexpected_frames;
  }
}

void Master::drain(std::int64_t now_ns) {
  can::Frame frame;
  for (int n = 0; n < 512 && port_.receive(frame); ++n) dispatch(frame, now_ns);
  if (port_.state() == can::BusState::kBusOff) {
    if (!bus_off_event_) {
      bus_off_event_ = true;
      raise(MasterEvent::kBusOff, -1, 0, now_ns);
    }
  } else {
    bus_off_event_ = false;
  }
}

// One expedited upload, step by step: sends the request, forwards an abort the client owes,
// and retries a timed-out request up to sdo_retries times. kBusy until the transfer has ended
// (kDone, kAborted, or kTimedOut after the last retry).
SdoStatus Master::pollUpload(Node& node, std::uint16_t index, std::uint8_t sub, std::int64_t now) {
  if (!node.sdo_sent) {
    send(node.sdo.startUpload(index, sub, now));
    node.sdo_sent = true;
    return SdoStatus::kBusy;
  }
  const SdoStatus s = node.sdo.poll(now);
  can::Frame abort_frame;
  if (node.sdo.takePendingAbort(abort_frame)) send(abort_frame);
  if (s == SdoStatus::kTimedOut && node.retries < config_.sdo_retries) {
    ++node.retries;
    node.sdo_sent = false;
    return SdoStatus::kBusy;
  }
  return s;
}

bool Master::stepStartup(int i, std::int64_t now) {
  Node& node = nodes_[i];
  const std::uint8_t id = node.config.node_id;
  const double since_ms = (now - node.phase_since_ns) / 1e6;
  auto enter = [&](Phase p) {
    node.phase = p;
    node.phase_since_ns = now;
  };
  switch (node.phase) {
    case Phase::kReset: {
      const std::uint8_t nmt[2] = {static_cast<std::uint8_t>(NmtCommand::kResetCommunication), id};
      node.booted = false;
      send(can::makeFrame(kNmtId, nmt));
      node.nmt_sent_ns = now;
      enter(Phase::kWaitBoot);
      return true;
    }
    case Phase::kWaitBoot:
      if (!node.booted && now - node.nmt_sent_ns >= config_.nmt_retry_ns) {
        const std::uint8_t nmt[2] = {static_cast<std::uint8_t>(NmtCommand::kResetCommunication),
                                     id};
        send(can::makeFrame(kNmtId, nmt));
        node.nmt_sent_ns = now;
      }
      if (node.booted) {
        node.identity_sub = kIdentityVendorId;
        node.sdo_sent = false;
        node.retries = 0;
        enter(Phase::kIdentity);
      } else if (now - node.phase_since_ns > config_.boot_timeout_ns) {
        fail(i, "no boot-up message (0x%03X) within %.0f ms of NMT reset communication",
             kHeartbeatBase + id, since_ms);
        return false;
      }
      return true;
    case Phase::kIdentity:
      if (!stepIdentity(i, now)) return false;
      if (node.phase == Phase::kIdentity && node.identity_sub > kIdentityProductCode) {
        node.write_index = 0;
        node.sdo_sent = false;
        node.retries = 0;
        enter(Phase::kConfigure);
      }
      return true;
    case Phase::kConfigure: {
      const SdoWrite& w = node.writes.writes[node.write_index];
      if (!node.sdo_sent) {
        send(node.sdo.startDownload(w.index, w.sub, w.value, w.size, now));
        node.sdo_sent = true;
        return true;
      }
      const SdoStatus s = node.sdo.poll(now);
      can::Frame abort_frame;
      if (node.sdo.takePendingAbort(abort_frame)) send(abort_frame);
      if (s == SdoStatus::kBusy) return true;
      if (s == SdoStatus::kAborted) {
        fail(i, "SDO download 0x%04X:%02X = 0x%X aborted with 0x%08X (%s)", w.index, w.sub, w.value,
             node.sdo.abortCode(), abortCodeText(node.sdo.abortCode()));
        return false;
      }
      if (s == SdoStatus::kTimedOut && node.retries < config_.sdo_retries) {
        ++node.retries;
        node.sdo_sent = false;  // resend the same write
        return true;
      }
      if (s == SdoStatus::kTimedOut) {
        fail(i, "SDO download 0x%04X:%02X = 0x%X got no answer within %.0f ms (%d attempts)",
             w.index, w.sub, w.value, config_.sdo_timeout_ns / 1e6, config_.sdo_retries + 1);
        return false;
      }
      node.sdo_sent = false;
      node.retries = 0;
      if (++node.write_index >= node.writes.count)
        enter(config_.verify_rated_torque ? Phase::kVerifyRated : Phase::kStart);
      return true;
    }
    case Phase::kVerifyRated: {
      const SdoStatus s = pollUpload(node, kRatedTorque, 0, now);
      if (s == SdoStatus::kBusy) return true;
      if (s != SdoStatus::kDone) {
        fail(i, "SDO upload of rated torque 0x6076 failed with 0x%08X (%s)", node.sdo.abortCode(),
             abortCodeText(node.sdo.abortCode()));
        return false;
      }
      const double board = node.config.units.rated_torque_mnm;
      if (std::fabs(node.sdo.uploadedValue() - board) > 0.5) {
        fail(i, "rated torque 0x6076 = %u mNm but the board says rated_torque_mnm = %.1f",
             node.sdo.uploadedValue(), board);
        return false;
      }
      node.sdo_sent = false;
      node.retries = 0;
      enter(Phase::kStart);
      return true;
    }
    case Phase::kStart: {
      const std::uint8_t nmt[2] = {static_cast<std::uint8_t>(NmtCommand::kStart), id};
      send(can::makeFrame(kNmtId, nmt));
      node.nmt_sent_ns = now;
      enter(Phase::kWaitOperational);
      return true;
    }
    case Phase::kWaitOperational:
      if (node.nmt != NmtState::kOperational && now - node.nmt_sent_ns >= config_.nmt_retry_ns) {
        const std::uint8_t nmt[2] = {static_cast<std::uint8_t>(NmtCommand::kStart), id};
        send(can::makeFrame(kNmtId, nmt));
        node.nmt_sent_ns = now;
      }
      if (node.nmt == NmtState::kOperational) {
        node.last_heartbeat_ns = now;  // the consumer starts now
        enter(Phase::kDone);
      } else if (now - node.phase_since_ns > config_.boot_timeout_ns) {
        fail(i,
             "heartbeat did not report operational (0x05) within %.0f ms of NMT start (last state "
             "0x%02X)",
             since_ms, static_cast<unsigned>(node.nmt));
        return false;
      }
      return true;
    case Phase::kDone:
      return true;
  }
  return true;
}

// Reads 0x1018:01 (vendor id), then :02 (product code), and refuses a node that is not the
// drive the board names: configuring a wrong drive is the commissioning error to catch.
bool Master::stepIdentity(int i, std::int64_t now) {
  Node& node = nodes_[i];
  const SdoStatus s = pollUpload(node, kIdentity, node.identity_sub, now);
  if (s == SdoStatus::kBusy) return true;
  const bool vendor = node.identity_sub == kIdentityVendorId;
  if (s == SdoStatus::kTimedOut) {
    fail(i,
         "SDO upload of the identity 0x1018:%02X (%s) got no answer within %.0f ms (%d attempts)",
         node.identity_sub, vendor ? "vendor id" : "product code", config_.sdo_timeout_ns / 1e6,
         config_.sdo_retries + 1);
    return false;
  }
  if (s != SdoStatus::kDone) {
    fail(i, "SDO upload of the identity 0x1018:%02X (%s) aborted with 0x%08X (%s)",
         node.identity_sub, vendor ? "vendor id" : "product code", node.sdo.abortCode(),
         abortCodeText(node.sdo.abortCode()));
    return false;
  }
  const std::uint32_t expected = vendor ? node.config.vendor_id : node.config.product_code;
  if (node.sdo.uploadedValue() != expected) {
    fail(i,
         "identity 0x1018:%02X %s = 0x%08X but the board says %s = 0x%08X: a different drive "
         "is on this node id",
         node.identity_sub, vendor ? "vendor id" : "product code", node.sdo.uploadedValue(),
         vendor ? "vendor_id" : "product_code", expected);
    return false;
  }
  ++node.identity_sub;
  node.sdo_sent = false;
  node.retries = 0;
  return true;
}

StartupStatus Master::startup(std::int64_t now_ns) {
  if (failed_) return StartupStatus::kFailed;
  if (started_) return StartupStatus::kReady;
  drain(now_ns);
  bool all_done = true;
  for (int i = 0; i < config_.drive_count; ++i) {
    if (!stepStartup(i, now_ns)) return StartupStatus::kFailed;
    all_done = all_done && nodes_[i].phase == Phase::kDone;
  }
  if (all_done) started_ = true;
  return all_done ? StartupStatus::kReady : StartupStatus::kInProgress;
}

void Master::processInputs(std::int64_t now_ns) {
  drain(now_ns);
  ++stats_.cycles;
  for (int i = 0; i < config_.drive_count; ++i) {
    Node& node = nodes_[i];
    JointFeedback& fb = node.feedback;
    if (sync_outstanding_) {
      if (node.tpdo1_seen) {
        fb.fresh = true;
        fb.consecutive_missed = 0;
        node.feedback_event = false;
      } else {
        fb.fresh = false;
        ++fb.consecutive_missed;
        ++fb.missed_total;
        if (fb.consecutive_missed >= config_.feedback_missed_max && !node.feedback_event) {
          node.feedback_event = true;
          raise(MasterEvent::kFeedbackLost, i, fb.consecutive_missed, now_ns);
        }
      }
    }
    if (node.tpdo1_seen) {
      const DriveUnits& u = node.config.units;
      fb.raw = node.sample;
      fb.position_rad = u.positionRad(node.sample.position);
      fb.velocity_rad_s = u.velocityRadPerS(node.sample.velocity);
      fb.torque_nm = u.torqueNm(node.sample.torque);
      fb.state = decodeStatusword(node.sample.statusword);
      fb.target_followed = fb.state == DriveState::kOperationEnabled &&
                           (node.sample.statusword & kStatusTargetFollowed) != 0;
      node.tpdo1_seen = false;
    }
    // Enabled but not following: the torque we send is not applied, the loop is open.
    if (fb.state == DriveState::kOperationEnabled && !fb.target_followed) {
      if (++node.target_ignored_cycles >= config_.target_ignored_max && !node.target_event) {
        node.target_event = true;
        raise(MasterEvent::kTargetIgnored, i, node.sample.statusword, now_ns);
      }
    } else {
      node.target_ignored_cycles = 0;
      node.target_event = false;
    }
    const bool faulted =
        fb.state == DriveState::kFault || fb.state == DriveState::kFaultReactionActive;
    if (faulted && !node.fault_event) {
      node.fault_event = true;
      raise(MasterEvent::kDriveFault, i, node.sample.statusword, now_ns);
    } else if (!faulted) {
      node.fault_event = false;
    }
    if (node.phase == Phase::kDone && !node.heartbeat_lost &&
        now_ns - node.last_heartbeat_ns > config_.heartbeat_timeout_ns) {
      node.heartbeat_lost = true;
      raise(MasterEvent::kHeartbeatLost, i,
            static_cast<std::uint32_t>((now_ns - node.last_heartbeat_ns) / 1000), now_ns);
    }
  }
}

void Master::setTorque(int drive, double joint_torque_nm) {
  nodes_[drive].torque_request_nm = joint_torque_nm;
}

void Master::setGoal(DriveGoal goal) {
  for (int i = 0; i < config_.drive_count; ++i) nodes_[i].goal = goal;
}

void Master::setGoal(int drive, DriveGoal goal) {
  nodes_[drive].goal = goal;
}

void Master::requestFaultReset(int drive) {
  for (int i = 0; i < config_.drive_count; ++i) {
    if (drive < 0 || drive == i) nodes_[i].fault_reset = true;
  }
}

void Master::sendOutputs(std::int64_t /*now_ns*/) {
  for (int i = 0; i < config_.drive_count; ++i) {
    Node& node = nodes_[i];
    const DriveState state = node.feedback.state;
    if (node.fault_reset && state != DriveState::kFault &&
        state != DriveState::kFaultReactionActive &&
        node.command.controlword != controlword::kFaultReset) {
      node.fault_reset = false;  // the reset took (or there was nothing to reset)
    }
    node.command.controlword =
        nextControlword(state, node.goal, node.fault_reset, node.command.controlword);
    const bool torque_allowed =
        state == DriveState::kOperationEnabled && node.goal == DriveGoal::kOperationEnabled;
    node.command.target_torque =
        torque_allowed ? node.config.units.torquePermille(node.torque_request_nm) : 0;
    if (send_rpdos_) send(packRpdo1(node.config.node_id, node.command));
  }
  send(can::makeFrame(kSyncId, {}));
  ++stats_.syncs_sent;
  sync_outstanding_ = true;
}

void Master::commandNmt(NmtCommand command) {
  for (int i = 0; i < config_.drive_count; ++i) {
    const std::uint8_t nmt[2] = {static_cast<std::uint8_t>(command), nodes_[i].config.node_id};
    send(can::makeFrame(kNmtId, nmt));
    nodes_[i].state_event = false;
  }
  switch (command) {
    case NmtCommand::kStart:
      expected_nmt_ = NmtState::kOperational;
      break;
    case NmtCommand::kStop:
      expected_nmt_ = NmtState::kStopped;
      break;
    case NmtCommand::kPreOperational:
      expected_nmt_ = NmtState::kPreOperational;
      break;
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication:
      expected_nmt_ = NmtState::kPreOperational;  // after the boot-up
      break;
  }
  send_rpdos_ = expected_nmt_ == NmtState::kOperational;
}

bool Master::allInNmtState(NmtState state) const {
  for (int i = 0; i < config_.drive_count; ++i) {
    if (nodes_[i].nmt != state) return false;
  }
  return true;
}

bool Master::allOperationEnabled() const {
  for (int i = 0; i < config_.drive_count; ++i) {
    if (nodes_[i].feedback.state != DriveState::kOperationEnabled) return false;
  }
  return true;
}

}  // namespace ius::canopen
