#pragma once
// One CAN or CAN FD frame as every backend and protocol sees it: the kernel's canfd_frame (which
// is layout-compatible with can_frame for the first 16 bytes) plus whether it is an FD frame and
// when it was received. Protocol code builds and reads these; it never sees a backend.
#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace ius::can {

inline constexpr std::uint8_t kClassicMaxLen = CAN_MAX_DLEN;  // 8
inline constexpr std::uint8_t kFdMaxLen = CANFD_MAX_DLEN;     // 64

struct Frame {
  canfd_frame raw{};  // can_id keeps the kernel flags: CAN_EFF_FLAG, CAN_RTR_FLAG, CAN_ERR_FLAG
  bool fd = false;    // true: a CAN FD frame (raw.flags may hold CANFD_BRS / CANFD_ESI)
  std::int64_t timestamp_ns = 0;  // receive time (port clock), or the time a log says

  std::uint32_t id() const { return raw.can_id & (isExtended() ? CAN_EFF_MASK : CAN_SFF_MASK); }
  bool isExtended() const { return (raw.can_id & CAN_EFF_FLAG) != 0; }
  bool isRemote() const { return (raw.can_id & CAN_RTR_FLAG) != 0; }
  bool isError() const { return (raw.can_id & CAN_ERR_FLAG) != 0; }
  std::uint8_t size() const { return raw.len; }
  const std::uint8_t* data() const { return raw.data; }
  std::uint8_t* data() { return raw.data; }
};

// A classical data frame with a standard (11-bit) id. Bytes beyond 8 are ignored.
Frame makeFrame(std::uint32_t id, std::span<const std::uint8_t> payload);
// A CAN FD frame (bit-rate switch on by default). len is rounded up to a valid FD length.
Frame makeFdFrame(std::uint32_t id, std::span<const std::uint8_t> payload,
                  bool bit_rate_switch = true);
Frame makeExtendedFrame(std::uint32_t id29, std::span<const std::uint8_t> payload);
Frame makeRemoteFrame(std::uint32_t id, std::uint8_t requested_len);

// CAN FD lengths are 0..8, 12, 16, 20, 24, 32, 48, 64.
std::uint8_t fdDlcForLength(std::uint8_t len);  // smallest DLC whose length holds len
std::uint8_t fdLengthForDlc(std::uint8_t dlc);
bool isValidFdLength(std::uint8_t len);
// A frame a port may put on the wire: length in range, RTR only on classical, no error flag.
bool isTransmittable(const Frame& frame);

// Conversions to and from the kernel structs (classical frames only for can_frame).
can_frame toCanFrame(const Frame& frame);
Frame fromCanFrame(const can_frame& frame);

// Little-endian field helpers used by CANopen and the F/T protocol.
inline void putU16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void putU32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint16_t getU16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t getU32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline std::int16_t getI16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(getU16(p));
}
inline std::int32_t getI32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(getU32(p));
}

}  // namespace ius::can
