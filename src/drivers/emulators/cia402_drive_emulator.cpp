#include "drivers/emulators/cia402_drive_emulator.hpp"

#include <algorithm>
#include <cstring>

#include "drivers/canopen/sdo.hpp"

namespace ius::emulators {

using namespace ius::canopen;

namespace {
constexpr std::uint16_t kConsumerHeartbeat = 0x1016;  // CiA 301; sub 1: node << 16 | time ms
bool isTpdoComm(std::uint16_t index) {
  return index >= kTpdoComm && index < kTpdoComm + 4;
}
}  // namespace

Cia402DriveEmulator::Cia402DriveEmulator(can::Port& port, const DriveEmulatorConfig& config)
    : port_(port), config_(config) {
  reset(false);
}

void Cia402DriveEmulator::add(std::uint16_t index, std::uint8_t sub, std::uint8_t size,
                              Access access, bool mappable, std::uint32_t value) {
  entries_[entry_count_++] = Entry{index, sub, size, access, mappable, value};
}

void Cia402DriveEmulator::reset(bool communication_only) {
  // Application objects survive a reset communication; communication objects go to defaults.
  std::array<Entry, kMaxEntries> app{};
  int app_count = 0;
  if (communication_only) {
    for (int i = 0; i < entry_count_; ++i) {
      if (entries_[i].index >= 0x6000) app[app_count++] = entries_[i];
    }
  }
  entry_count_ = 0;
  add(kDeviceType, 0, 4, kRo, false, 0x00020192);  // CiA 402 servo drive
  add(kErrorRegister, 0, 1, kRo, false, 0);
  add(kProducerHeartbeat, 0, 2, kRw, false, 0);
  add(kIdentity, 0, 1, kRo, false, 4);
  add(kIdentity, kIdentityVendorId, 4, kRo, false, config_.vendor_id);
  add(kIdentity, kIdentityProductCode, 4, kRo, false, config_.product_code);
  add(kIdentity, kIdentityRevision, 4, kRo, false, config_.revision);
  add(kIdentity, kIdentitySerial, 4, kRo, false, config_.serial);
  add(kConsumerHeartbeat, 0, 1, kRo, false, 1);
  add(kConsumerHeartbeat, 1, 4, kRw, false,
      (static_cast<std::uint32_t>(config_.consumer_heartbeat_node) << 16) |
          config_.consumer_heartbeat_ms);
  add(kRpdoComm, 0, 1, kRo, false, 2);
  add(kRpdoComm, 1, 4, kRw, false, kRpdoBase[0] + config_.node_id + kPdoDisabledBit);
  add(kRpdoComm, 2, 1, kRw, false, 0xFF);
  add(kRpdoMap, 0, 1, kRw, false, 0);
  for (std::uint8_t s = 1; s <= 8; ++s) add(kRpdoMap, s, 4, kRw, false, 0);
  for (int p = 0; p < 2; ++p) {
    const auto comm = static_cast<std::uint16_t>(kTpdoComm + p),
               map = static_cast<std::uint16_t>(kTpdoMap + p);
    add(comm, 0, 1, kRo, false, 2);
    add(comm, 1, 4, kRw, false,
        kTpdoBase[p] + config_.node_id + kPdoDisabledBit + kPdoNoRtrBit);  // no RTR
    add(comm, 2, 1, kRw, false, 0xFF);
    add(map, 0, 1, kRw, false, 0);
    for (std::uint8_t s = 1; s <= 8; ++s) add(map, s, 4, kRw, false, 0);
  }
  if (app_count > 0) {
    for (int i = 0; i < app_count; ++i) entries_[entry_count_++] = app[i];
  } else {
    add(kControlword, 0, 2, kRw, true, 0);
    add(kStatusword, 0, 2, kRo, true, statuswordFor(state_));
    add(kModesOfOperation, 0, 1, kRw, false, 0);
    add(kModesDisplay, 0, 1, kRo, true, 0);
    add(kPositionActual, 0, 4, kRo, true, 0);
    add(kVelocityActual, 0, 4, kRo, true, 0);
    add(kTargetTorque, 0, 2, kRw, true, 0);
    add(kMaxTorque, 0, 2, kRw, false, config_.max_torque_permille);
    add(kRatedTorque, 0, 4, kRw, false, config_.rated_torque_mnm);
    add(kTorqueActual, 0, 2, kRo, true, 0);
  }
  nmt_ = NmtState::kBootUp;
  boot_pending_ = true;
  rpdo_pending_ = false;
  consumer_armed_ = false;  // consumption restarts with the next heartbeat seen
}

Cia402DriveEmulator::Entry* Cia402DriveEmulator::find(std::uint16_t index, std::uint8_t sub) {
  for (int i = 0; i < entry_count_; ++i) {
    if (entries_[i].index == index && entries_[i].sub == sub) return &entries_[i];
  }
  return nullptr;
}

bool Cia402DriveEmulator::indexExists(std::uint16_t index) const {
  for (int i = 0; i < entry_count_; ++i) {
    if (entries_[i].index == index) return true;
  }
  return false;
}

std::uint32_t Cia402DriveEmulator::get(std::uint16_t index, std::uint8_t sub) {
  const Entry* e = find(index, sub);
  return e ? e->value : 0;
}

void Cia402DriveEmulator::set(std::uint16_t index, std::uint8_t sub, std::uint32_t value) {
  if (Entry* e = find(index, sub)) e->value = value;
}

void Cia402DriveEmulator::send(const can::Frame& frame) {
  if (!silent_) port_.send(frame);
}

bool Cia402DriveEmulator::followsTarget() {
  return state_ == DriveState::kOperationEnabled && !target_ignored_ &&
         static_cast<std::int8_t>(get(kModesOfOperation, 0)) == kModeCst;
}

void Cia402DriveEmulator::syncStatusword() {
  const std::uint16_t followed = followsTarget() ? kStatusTargetFollowed : 0;
  set(kStatusword, 0, static_cast<std::uint16_t>(statuswordFor(state_) | followed));
  set(kModesDisplay, 0, get(kModesOfOperation, 0));
}

void Cia402DriveEmulator::powerCycle(std::int64_t now_ns) {
  entry_count_ = 0;
  state_ = DriveState::kNotReadyToSwitchOn;
  controlword_ = 0;
  reset(false);
  next_heartbeat_ns_ = now_ns;
}

void Cia402DriveEmulator::setFeedback(std::int32_t position, std::int32_t velocity,
                                      std::int16_t torque) {
  if (feedback_frozen_) return;
  set(kPositionActual, 0, static_cast<std::uint32_t>(position + position_offset_));
  set(kVelocityActual, 0, static_cast<std::uint32_t>(velocity));
  set(kTorqueActual, 0, static_cast<std::uint16_t>(torque));
}

std::int16_t Cia402DriveEmulator::appliedTorquePermille() const {
  auto self = const_cast<Cia402DriveEmulator*>(this);
  if (!self->followsTarget()) return 0;
  const auto target = static_cast<std::int16_t>(self->get(kTargetTorque, 0));
  const auto limit = static_cast<std::int32_t>(self->get(kMaxTorque, 0));
  return static_cast<std::int16_t>(std::max(-limit, std::min<std::int32_t>(limit, target)));
}

void Cia402DriveEmulator::raiseFault(std::uint16_t code) {
  raiseFault(code, 0);
}

void Cia402DriveEmulator::sendEmcy(std::uint16_t code, std::uint8_t cause) {
  const std::uint8_t reg = emcy::errorRegisterFor(code);
  set(kErrorRegister, 0, reg);
  error_active_ = code != emcy::kErrorReset;
  last_emcy_code_ = code;
  if (nmt_ == NmtState::kStopped) return;  // CiA 301: no EMCY in Stopped (the state is kept)
  std::uint8_t frame[8] = {0, 0, reg, cause, 0, 0, 0, 0};
  can::putU16(frame, code);
  send(can::makeFrame(kEmcyBase + config_.node_id, frame));
  ++emcys_;
}

void Cia402DriveEmulator::resetError() {
  if (error_active_) sendEmcy(emcy::kErrorReset, 0);
}

void Cia402DriveEmulator::raiseFault(std::uint16_t code, std::uint8_t cause) {
  // The fault reaction: torque off and brake engaged now (appliedTorquePermille() and
  // brakeEngaged() follow the state), Fault once the reaction time has passed.
  state_ = DriveState::kFaultReactionActive;
  fault_reaction_ = true;
  fault_reaction_end_ns_ = now_ns_ + config_.fault_reaction_ns;
  syncStatusword();
  sendEmcy(code, cause);
}

void Cia402DriveEmulator::onCommunicationLoss(CommLoss cause, std::int64_t now_ns) {
  if (comm_loss_ == CommLoss::kNone) {
    comm_loss_ = cause;
    comm_loss_at_ns_ = now_ns;
  }
  const bool powered =
      state_ == DriveState::kOperationEnabled || state_ == DriveState::kQuickStopActive;
  if (powered) {
    raiseFault(emcyCodeFor(cause), static_cast<std::uint8_t>(cause));
    return;
  }
  // Torque already off: report, no state change (reset when the master is back).
  sendEmcy(emcyCodeFor(cause), static_cast<std::uint8_t>(cause));
}

void Cia402DriveEmulator::applyControl(std::uint16_t controlword) {
  const DriveState before = state_;
  state_ = applyControlword(state_, controlword, controlword_);
  controlword_ = controlword;
  // A fault reset cleared the fault: the error is gone (CiA 301 EMCY 0x0000).
  if (before == DriveState::kFault && state_ != DriveState::kFault) resetError();
  // The SYNC watchdog runs from the moment the torque comes on, not from the last SYNC before.
  if (state_ == DriveState::kOperationEnabled && before != DriveState::kOperationEnabled) {
    last_sync_ns_ = std::max(last_sync_ns_, now_ns_);
  }
}

void Cia402DriveEmulator::watchMaster(std::int64_t now_ns) {
  if (config_.sync_timeout_ns > 0 && state_ == DriveState::kOperationEnabled &&
      now_ns - last_sync_ns_ > config_.sync_timeout_ns) {
    onCommunicationLoss(CommLoss::kSync, now_ns);
  }
  const std::uint32_t consumer = get(kConsumerHeartbeat, 1);
  const auto consumer_ms = static_cast<std::int64_t>(consumer & 0xFFFF);
  if (consumer_armed_ && consumer_ms > 0 && now_ns - consumer_last_ns_ > consumer_ms * 1'000'000) {
    consumer_armed_ = false;  // one event per loss; re-armed by the next heartbeat
    onCommunicationLoss(CommLoss::kHeartbeat, now_ns);
  }
  if (fault_reaction_ && now_ns >= fault_reaction_end_ns_) {
    fault_reaction_ = false;
    state_ = DriveState::kFault;
    syncStatusword();
  }
}

void Cia402DriveEmulator::abortNextAccess(std::uint16_t index, std::uint8_t sub,
                                          std::uint32_t code) {
  abort_index_ = index;
  abort_sub_ = sub;
  abort_code_ = code;
}

void Cia402DriveEmulator::poll(std::int64_t now_ns) {
  now_ns_ = now_ns;
  if (boot_pending_) {
    boot_pending_ = false;
    const std::uint8_t boot[1] = {0x00};
    send(can::makeFrame(kHeartbeatBase + config_.node_id, boot));
    nmt_ = NmtState::kPreOperational;
    next_heartbeat_ns_ = now_ns;
    if (state_ == DriveState::kNotReadyToSwitchOn)
      state_ = DriveState::kSwitchOnDisabled;  // self-test passed
    syncStatusword();
  }
  can::Frame frame;
  for (int n = 0; n < 256 && port_.receive(frame); ++n) {
    if (frame.isError() || frame.isExtended() || frame.isRemote()) continue;
    const std::uint32_t id = frame.id();
    if (id == kNmtId) {
      onNmt(frame, now_ns);
      continue;
    }
    if (id > kHeartbeatBase && id < kHeartbeatBase + 0x80 && frame.size() >= 1 &&
        id - kHeartbeatBase == ((get(kConsumerHeartbeat, 1) >> 16) & 0x7F)) {
      consumer_armed_ = true;
      consumer_last_ns_ = now_ns;
      // The lost master is back: a loss that changed no state is over.
      if (error_active_ && comm_loss_ == CommLoss::kHeartbeat && state_ != DriveState::kFault &&
          state_ != DriveState::kFaultReactionActive)
        resetError();
      continue;
    }
    if (nmt_ == NmtState::kStopped) continue;  // CiA 301: only NMT and error control
    if (id == kSyncId)
      onSync();
    else if (id == kSdoRxBase + config_.node_id)
      onSdo(frame);
    else if (nmt_ == NmtState::kOperational && id == (get(kRpdoComm, 1) & 0x7FF) &&
             !(get(kRpdoComm, 1) & kPdoDisabledBit)) {
      std::memcpy(rpdo_data_.data(), frame.data(), frame.size());
      std::memset(rpdo_data_.data() + frame.size(), 0, rpdo_data_.size() - frame.size());
      rpdo_pending_ = true;
    }
  }
  watchMaster(now_ns);
  const std::uint32_t period_ms = get(kProducerHeartbeat, 0);
  if (period_ms > 0 && now_ns >= next_heartbeat_ns_) {
    const std::uint8_t hb[1] = {static_cast<std::uint8_t>(nmt_)};
    send(can::makeFrame(kHeartbeatBase + config_.node_id, hb));
    next_heartbeat_ns_ = now_ns + static_cast<std::int64_t>(period_ms) * 1000000;
  }
}

void Cia402DriveEmulator::onNmt(const can::Frame& frame, std::int64_t now_ns) {
  if (frame.size() < 2 || (frame.data()[1] != 0 && frame.data()[1] != config_.node_id)) return;
  switch (static_cast<NmtCommand>(frame.data()[0])) {
    case NmtCommand::kStart:
      nmt_ = NmtState::kOperational;
      break;
    case NmtCommand::kStop:
      nmt_ = NmtState::kStopped;
      break;
    case NmtCommand::kPreOperational:
      nmt_ = NmtState::kPreOperational;
      break;
    case NmtCommand::kResetNode:
      powerCycle(now_ns);
      break;
    case NmtCommand::kResetCommunication:
      reset(true);
      next_heartbeat_ns_ = now_ns;
      break;
  }
}

std::uint32_t Cia402DriveEmulator::checkWrite(Entry& e, std::uint32_t value) {
  const bool is_map = (e.index >= kRpdoMap && e.index < kRpdoMap + 4) ||
                      (e.index >= kTpdoMap && e.index < kTpdoMap + 4);
  if (is_map) {
    const std::uint16_t comm = static_cast<std::uint16_t>(e.index - 0x200);
    if (!(get(comm, 1) & kPdoDisabledBit)) return abort::kDeviceState;  // map only a disabled PDO
    if (e.sub > 0) return get(e.index, 0) == 0 ? 0 : abort::kUnsupportedAccess;
    if (value > 8) return abort::kValueRange;
    std::uint32_t bits = 0;
    for (std::uint8_t s = 1; s <= value; ++s) {
      const std::uint32_t m = get(e.index, s);
      Entry* target = find(static_cast<std::uint16_t>(m >> 16), static_cast<std::uint8_t>(m >> 8));
      if (!target || !target->mappable || target->size * 8 != (m & 0xFF))
        return abort::kNotMappable;
      bits += m & 0xFF;
    }
    if (bits > 64u) return abort::kPdoTooLong;  // classic CiA 301 PDO: 8 bytes
    return 0;
  }
  if (isTpdoComm(e.index) && e.sub == 1 && !(value & kPdoNoRtrBit))
    return abort::kValueRange;  // this drive answers no remote requests
  if (e.index == kModesOfOperation) {
    const auto mode = static_cast<std::int8_t>(value);
    if (mode != kModeCst && mode != kModeCsv && mode != kModeCsp) return abort::kValueRange;
  }
  if (e.index == kMaxTorque && value > 0x7FFF) return abort::kValueRange;
  return 0;
}

void Cia402DriveEmulator::onSdo(const can::Frame& frame) {
  if (frame.size() != 8) return;
  const std::uint8_t* d = frame.data();
  const std::uint8_t cmd = d[0];
  const std::uint16_t index = can::getU16(d + 1);
  const std::uint8_t sub = d[3];
  const std::uint32_t reply_cob = kSdoTxBase + config_.node_id;
  auto abortWith = [&](std::uint32_t code) {
    ++sdo_aborts_;
    send(sdoAbort(reply_cob, index, sub, code));
  };
  if (cmd == 0x80) return;  // the client aborted
  if (abort_code_ != 0 && index == abort_index_ && sub == abort_sub_) {
    const std::uint32_t code = abort_code_;
    abort_code_ = 0;
    abortWith(code);
    return;
  }
  Entry* e = find(index, sub);
  if (!e) {
    abortWith(indexExists(index) ? abort::kNoSubindex : abort::kNoObject);
    return;
  }
  if (cmd == 0x40) {
    send(sdoUploadResponse(config_.node_id, index, sub, e->value, e->size));
    return;
  }
  if ((cmd & 0xE2) != 0x22) {  // not an expedited download
    abortWith(abort::kBadCommand);
    return;
  }
  const std::uint8_t size =
      (cmd & 0x01) ? static_cast<std::uint8_t>(4 - ((cmd >> 2) & 0x03)) : e->size;
  if (e->access == kRo) {
    abortWith(abort::kReadOnly);
    return;
  }
  if (size != e->size) {
    abortWith(abort::kLengthMismatch);
    return;
  }
  std::uint32_t value = can::getU32(d + 4);
  if (size < 4) value &= (1u << (8 * size)) - 1u;
  if (const std::uint32_t code = checkWrite(*e, value)) {
    abortWith(code);
    return;
  }
  e->value = value;
  if (index == kControlword) {
    applyControl(static_cast<std::uint16_t>(value));
    syncStatusword();
  }
  send(sdoDownloadResponse(config_.node_id, index, sub));
}

void Cia402DriveEmulator::onSync() {
  ++syncs_;
  last_sync_ns_ = now_ns_;
  if (nmt_ != NmtState::kOperational) return;
  if (fault_reaction_) {
    // The fault reaction (torque off, brake on) completes by the next SYNC at the latest.
    fault_reaction_ = false;
    state_ = DriveState::kFault;
  }
  if (rpdo_pending_) {
    rpdo_pending_ = false;
    ++rpdos_;
    std::uint32_t offset = 0;
    const std::uint32_t count = get(kRpdoMap, 0);
    for (std::uint8_t s = 1; s <= count; ++s) {
      const std::uint32_t m = get(kRpdoMap, s);
      const std::uint32_t bytes = (m & 0xFF) / 8;
      std::uint32_t value = 0;
      for (std::uint32_t b = 0; b < bytes; ++b)
        value |= static_cast<std::uint32_t>(rpdo_data_[offset + b]) << (8 * b);
      offset += bytes;
      const auto index = static_cast<std::uint16_t>(m >> 16);
      if (index == kControlword) applyControl(static_cast<std::uint16_t>(value));
      set(index, static_cast<std::uint8_t>(m >> 8), value);
    }
  }
  syncStatusword();
  sendTpdo(0);
  sendTpdo(1);
}

void Cia402DriveEmulator::sendTpdo(int pdo) {
  const auto comm = static_cast<std::uint16_t>(kTpdoComm + pdo),
             map = static_cast<std::uint16_t>(kTpdoMap + pdo);
  const std::uint32_t cob = get(comm, 1);
  if (cob & kPdoDisabledBit || pdo_silent_) return;
  const std::uint32_t type = get(comm, 2);
  if (type == 0 || type > 240 || syncs_ % type != 0) return;
  std::uint8_t data[64] = {};
  std::uint32_t offset = 0;
  const std::uint32_t count = get(map, 0);
  for (std::uint8_t s = 1; s <= count; ++s) {
    const std::uint32_t m = get(map, s);
    const std::uint32_t bytes = (m & 0xFF) / 8;
    const std::uint32_t value =
        get(static_cast<std::uint16_t>(m >> 16), static_cast<std::uint8_t>(m >> 8));
    for (std::uint32_t b = 0; b < bytes; ++b)
      data[offset + b] = static_cast<std::uint8_t>(value >> (8 * b));
    offset += bytes;
  }
  const std::span<const std::uint8_t> payload(data, offset);
  send(can::makeFrame(cob & 0x7FF, payload));
}

}  // namespace ius::emulators
