#include "drivers/emulators/ati_ft_emulator.hpp"

#include <algorithm>
#include <cmath>

#include "drivers/ft/ati_netft_protocol.hpp"

namespace ius::emulators {

AtiFtEmulator::AtiFtEmulator(can::Port& port, const FtEmulatorConfig& config)
    : port_(port), config_(config) {}

void AtiFtEmulator::poll(std::int64_t) {
  can::Frame frame;
  for (int n = 0; n < 64 && port_.receive(frame); ++n) {
    if (frame.isError() || frame.isExtended() || frame.id() != config_.base_id || frame.size() < 1)
      continue;
    if (frame.data()[0] == ft::kOpShortData) {
      reply();
    } else if (frame.data()[0] == ft::kOpBias) {
      for (int i = 0; i < 6; ++i) {
        const double per = i < 3 ? config_.counts_per_force : config_.counts_per_torque;
        bias_[i] = static_cast<std::int32_t>(std::lround(load_[i] * per));
      }
    }
  }
}

void AtiFtEmulator::reply() {
  std::array<std::int16_t, 6> counts{};
  std::uint16_t status = 0;
  for (int i = 0; i < 6; ++i) {
    const double per = i < 3 ? config_.counts_per_force : config_.counts_per_torque;
    const double value = std::nearbyint((load_[i] + offset_[i]) * per) - bias_[i];
    if (value >= INT16_MAX || value <= INT16_MIN) status |= ft::kStatusSaturated;
    counts[i] =
        static_cast<std::int16_t>(std::max<double>(INT16_MIN, std::min<double>(INT16_MAX, value)));
  }
  if (!frozen_) ++counter_;
  ++served_;
  if (silent_) return;
  std::uint8_t a[8], b[8];
  can::putU16(a, static_cast<std::uint16_t>(counts[0]));      // Fx
  can::putU16(a + 2, static_cast<std::uint16_t>(counts[3]));  // Tx
  can::putU16(a + 4, static_cast<std::uint16_t>(counts[1]));  // Fy
  can::putU16(a + 6, static_cast<std::uint16_t>(counts[4]));  // Ty
  can::putU16(b, static_cast<std::uint16_t>(counts[2]));      // Fz
  can::putU16(b + 2, static_cast<std::uint16_t>(counts[5]));  // Tz
  can::putU16(b + 4, status);
  can::putU16(b + 6, counter_);
  port_.send(can::makeFrame(config_.base_id + ft::kReplyForceTorqueOffset, a));
  port_.send(can::makeFrame(config_.base_id + ft::kReplyStatusOffset, b));
}

}  // namespace ius::emulators
