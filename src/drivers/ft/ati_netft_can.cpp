#include "drivers/ft/ati_netft_can.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "drivers/ft/ati_netft_protocol.hpp"

namespace ius::ft {

AtiNetFtCanDriver::AtiNetFtCanDriver(can::Port& port, const FtDriverConfig& config)
    : port_(port), config_(config) {
  if (!(config.counts_per_force > 0) || !(config.counts_per_torque > 0)) {
    throw std::invalid_argument(
        "ATI F/T driver: counts_per_force = " + std::to_string(config.counts_per_force) +
        ", counts_per_torque = " + std::to_string(config.counts_per_torque) +
        ": expected both > 0");
  }
  if (config.base_id + kReplyStatusOffset > CAN_SFF_MASK) {
    throw std::invalid_argument("ATI F/T driver: base_id = " + std::to_string(config.base_id) +
                                ": expected base_id + 6 <= 0x7FF");
  }
}

void AtiNetFtCanDriver::requestSample(std::int64_t) {
  const std::uint8_t op[1] = {kOpShortData};
  ++stats_.requests;
  if (port_.send(can::makeFrame(config_.base_id, op)) != can::SendStatus::kOk)
    ++stats_.send_failures;
}

void AtiNetFtCanDriver::requestDeviceBias() {
  const std::uint8_t op[1] = {kOpBias};
  if (port_.send(can::makeFrame(config_.base_id, op)) != can::SendStatus::kOk)
    ++stats_.send_failures;
}

void AtiNetFtCanDriver::processInputs(std::int64_t now_ns) {
  can::Frame frame;
  for (int n = 0; n < 64 && port_.receive(frame); ++n) onFrame(frame, now_ns);
  updateStale(now_ns);
}

bool AtiNetFtCanDriver::onFrame(const can::Frame& frame, std::int64_t now_ns) {
  if (frame.isError() || frame.isExtended() || frame.isRemote()) return false;
  const std::uint32_t id = frame.id();
  const std::uint8_t* d = frame.data();
  if (id == config_.base_id + kReplyForceTorqueOffset) {
    if (frame.size() != kReplyBytes) return true;
    if (have_first_half_) ++stats_.incomplete;  // the previous base+6 never came
    for (int i = 0; i < 4; ++i) first_half_[i] = can::getI16(d + 2 * i);
    have_first_half_ = true;
    return true;
  }
  if (id != config_.base_id + kReplyStatusOffset) return false;
  if (frame.size() != kReplyBytes) return true;
  if (!have_first_half_) {
    ++stats_.incomplete;
    return true;
  }
  have_first_half_ = false;
  const std::int16_t fz = can::getI16(d), tz = can::getI16(d + 2);
  const std::uint16_t status = can::getU16(d + 4), counter = can::getU16(d + 6);
  FtReading& r = reading_;
  const bool first = !r.valid;
  if (!first) {
    const auto step = static_cast<std::uint16_t>(counter - r.sample_counter);
    if (step == 0)
      ++stats_.repeated;
    else if (step > 1)
      stats_.counter_gaps += step - 1u;
  }
  const bool is_new = first || counter != r.sample_counter;
  r.counts = {first_half_[0], first_half_[2], fz, first_half_[1], first_half_[3], tz};
  r.status = status;
  r.sample_counter = counter;
  // The reading is as old as its sample: a repeated counter is the same sample again (a stuck
  // sensor), so it must age, not look fresh.
  if (is_new) r.stamp_ns = frame.timestamp_ns != 0 ? frame.timestamp_ns : now_ns;
  bool saturated = (status & (kStatusSaturated | kStatusError)) != 0;
  for (int i = 0; i < 6; ++i) {
    const double per = i < 3 ? config_.counts_per_force : config_.counts_per_torque;
    r.untared[i] = r.counts[i] / per;
    if (r.counts[i] == INT16_MAX || r.counts[i] == INT16_MIN) saturated = true;
    const double range = i < 3 ? config_.force_range_n : config_.torque_range_nm;
    if (range > 0 && std::fabs(r.untared[i]) > range) saturated = true;
  }
  r.wrench = r.untared - tare_;
  if (saturated) ++stats_.saturations;
  r.saturated = saturated;
  r.valid = true;
  ++stats_.samples;
  if (is_new) last_new_sample_ns_ = now_ns;
  updateStale(now_ns);
  return true;
}

void AtiNetFtCanDriver::tare() {
  tare_ = reading_.untared;
  reading_.wrench = reading_.untared - tare_;
}

void AtiNetFtCanDriver::updateStale(std::int64_t now_ns) {
  reading_.stale = !reading_.valid || now_ns - last_new_sample_ns_ > config_.stale_after_ns;
}

}  // namespace ius::ft
