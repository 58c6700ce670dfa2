#include "drivers/can/can_frame.hpp"

#include <algorithm>

namespace ius::can {

namespace {
constexpr std::uint8_t kFdLengths[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};

void copyPayload(Frame& frame, std::span<const std::uint8_t> payload, std::size_t max_len) {
  const std::size_t n = std::min(payload.size(), max_len);
  if (n > 0) std::memcpy(frame.raw.data, payload.data(), n);
  frame.raw.len = static_cast<std::uint8_t>(n);
}
}  // namespace

Frame makeFrame(std::uint32_t id, std::span<const std::uint8_t> payload) {
  Frame frame;
  frame.raw.can_id = id & CAN_SFF_MASK;
  copyPayload(frame, payload, kClassicMaxLen);
  return frame;
}

Frame makeFdFrame(std::uint32_t id, std::span<const std::uint8_t> payload, bool bit_rate_switch) {
  Frame frame;
  frame.fd = true;
  frame.raw.can_id = id & CAN_SFF_MASK;
  copyPayload(frame, payload, kFdMaxLen);
  // Padding bytes stay zero; the wire carries the DLC's length.
  frame.raw.len = fdLengthForDlc(fdDlcForLength(frame.raw.len));
  frame.raw.flags = bit_rate_switch ? CANFD_BRS : 0;
  return frame;
}

Frame makeExtendedFrame(std::uint32_t id29, std::span<const std::uint8_t> payload) {
  Frame frame;
  frame.raw.can_id = (id29 & CAN_EFF_MASK) | CAN_EFF_FLAG;
  copyPayload(frame, payload, kClassicMaxLen);
  return frame;
}

Frame makeRemoteFrame(std::uint32_t id, std::uint8_t requested_len) {
  Frame frame;
  frame.raw.can_id = (id & CAN_SFF_MASK) | CAN_RTR_FLAG;
  frame.raw.len = std::min<std::uint8_t>(requested_len, kClassicMaxLen);
  return frame;
}

std::uint8_t fdDlcForLength(std::uint8_t len) {
  for (std::uint8_t dlc = 0; dlc < 16; ++dlc) {
    if (kFdLengths[dlc] >= len) return dlc;
  }
  return 15;
}

std::uint8_t fdLengthForDlc(std::uint8_t dlc) {
  return kFdLengths[dlc & 0x0F];
}

bool isValidFdLength(std::uint8_t len) {
  return fdLengthForDlc(fdDlcForLength(len)) == len;
}

bool isTransmittable(const Frame& frame) {
  if (frame.isError()) return false;
  if (frame.fd) return !frame.isRemote() && isValidFdLength(frame.raw.len);
  return frame.raw.len <= kClassicMaxLen;
}

can_frame toCanFrame(const Frame& frame) {
  can_frame out{};
  out.can_id = frame.raw.can_id;
  out.len = std::min<std::uint8_t>(frame.raw.len, kClassicMaxLen);
  std::memcpy(out.data, frame.raw.data, out.len);
  return out;
}

Frame fromCanFrame(const can_frame& in) {
  Frame frame;
  frame.raw.can_id = in.can_id;
  frame.raw.len = std::min<std::uint8_t>(in.len, kClassicMaxLen);
  std::memcpy(frame.raw.data, in.data, frame.raw.len);
  return frame;
}

}  // namespace ius::can
