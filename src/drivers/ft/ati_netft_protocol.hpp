#pragma once
// ATI Net F/T over CAN (REFERENCES.md): a one-byte request to the base id; the answer is two
// frames, base+5 = Fx, Tx, Fy, Ty and base+6 = Fz, Tz, status, sample counter, all int16
// little-endian counts. Opcode 0x04 sets the bias (the sensor zeroes itself on its current load).
#include <cstdint>

namespace ius::ft {

inline constexpr std::uint8_t kOpShortData = 0x02;
inline constexpr std::uint8_t kOpBias = 0x04;
inline constexpr std::uint32_t kReplyForceTorqueOffset = 5;  // Fx Tx Fy Ty
inline constexpr std::uint32_t kReplyStatusOffset = 6;       // Fz Tz status counter
inline constexpr std::uint8_t kRequestBytes = 1;
inline constexpr std::uint8_t kReplyBytes = 8;
inline constexpr int kRepliesPerRequest = 2;

// Status bits as the emulator sets them; on the real sensor any non-zero status is an error.
inline constexpr std::uint16_t kStatusError = 0x8000;
inline constexpr std::uint16_t kStatusSaturated = 0x0400;

}  // namespace ius::ft
