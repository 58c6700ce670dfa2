#pragma once
// How long a frame occupies the wire. Two views:
//  - exact: the frame's real bit stream (CRC, dynamic stuffing) counted bit by bit, used by the
//    virtual bus so a frame takes its real time;
//  - worst case: the classical bound (Davis, Burns, Bril, Lukkien 2007) with every stuffable bit
//    stuffed, used by the bus schedule. Both include the 3-bit interframe space.
#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace ius::can {

struct BitRates {
  std::uint32_t nominal = 1000000;  // arbitration phase, bit/s
  std::uint32_t data = 0;           // CAN FD data phase with BRS; 0 = same as nominal
};

// Bits at the nominal rate and bits at the data rate (the latter only for FD frames with BRS).
struct FrameBits {
  int nominal_bits = 0;
  int data_bits = 0;
  std::int64_t durationNs(const BitRates& rates) const;
  double durationUs(const BitRates& rates) const { return durationNs(rates) / 1000.0; }
};

// Exact bit count of this frame as transmitted (stuff bits from its actual content).
FrameBits exactFrameBits(const Frame& frame);

// Worst-case bit count for a frame of this shape, whatever its id and data.
FrameBits worstCaseFrameBits(std::uint8_t len, bool extended, bool fd, bool bit_rate_switch);

// CRC-15 of classical CAN over `count` bits (MSB first in `bits`, one bit per byte).
std::uint16_t crc15(const std::uint8_t* bits, int count);

}  // namespace ius::can
