#include "drivers/can/frame_timing.hpp"

#include <array>

namespace ius::can {

namespace {

// Bits after the CRC sequence that are never stuffed: CRC delimiter, ACK slot, ACK delimiter,
// 7 EOF, 3 interframe space.
constexpr int kClassicTrailerBits = 1 + 1 + 1 + 7 + 3;
// FD: the same, the CRC delimiter counted at the nominal rate (conservative).
constexpr int kFdNominalTrailerBits = kClassicTrailerBits;

class BitStream {
 public:
  void push(std::uint32_t value, int width) {
    for (int i = width - 1; i >= 0; --i)
      bits_[count_++] = static_cast<std::uint8_t>((value >> i) & 1u);
  }
  int size() const { return count_; }
  const std::uint8_t* data() const { return bits_.data(); }
  // Stuff bits a transmitter inserts in bits [0, end): after 5 equal bits (stuff bits count
  // towards the next run). `boundary` splits the count into bits before and after it.
  void countStuff(int end, int boundary, int& before, int& after) const {
    before = after = 0;
    int run = 0;
    std::uint8_t last = 2;
    for (int i = 0; i < end; ++i) {
      if (bits_[i] == last) {
        ++run;
      } else {
        last = bits_[i];
        run = 1;
      }
      if (run == 5) {
        (i < boundary ? before : after) += 1;
        last = static_cast<std::uint8_t>(1 - last);  // the stuff bit starts a new run
        run = 1;
      }
    }
  }

 private:
  std::array<std::uint8_t, 700> bits_{};
  int count_ = 0;
};

}  // namespace

std::int64_t FrameBits::durationNs(const BitRates& rates) const {
  const std::uint32_t data_rate = rates.data != 0 ? rates.data : rates.nominal;
  // Round up: a frame never takes less time than its bits.
  const std::int64_t nominal =
      (static_cast<std::int64_t>(nominal_bits) * 1000000000 + rates.nominal - 1) / rates.nominal;
  const std::int64_t data =
      (static_cast<std::int64_t>(data_bits) * 1000000000 + data_rate - 1) / data_rate;
  return nominal + data;
}

std::uint16_t crc15(const std::uint8_t* bits, int count) {
  std::uint16_t crc = 0;
  for (int i = 0; i < count; ++i) {
    const bool next = (bits[i] ^ ((crc >> 14) & 1u)) != 0;
    crc = static_cast<std::uint16_t>((crc << 1) & 0x7FFF);
    if (next) crc ^= 0x4599;
  }
  return crc;
}

FrameBits exactFrameBits(const Frame& frame) {
  BitStream s;
  const bool ext = frame.isExtended();
  const std::uint32_t id = frame.id();
  const std::uint8_t len = frame.raw.len;
  FrameBits out;
  if (!frame.fd) {
    const bool rtr = frame.isRemote();
    s.push(0, 1);  // SOF
    if (ext) {
      s.push(id >> 18, 11);
      s.push(1, 1);  // SRR
      s.push(1, 1);  // IDE
      s.push(id & 0x3FFFF, 18);
      s.push(rtr ? 1 : 0, 1);
      s.push(0, 2);  // r1 r0
    } else {
      s.push(id, 11);
      s.push(rtr ? 1 : 0, 1);
      s.push(0, 1);  // IDE
      s.push(0, 1);  // r0
    }
    s.push(len, 4);
    if (!rtr) {
      for (int i = 0; i < len; ++i) s.push(frame.raw.data[i], 8);
    }
    const std::uint16_t crc = crc15(s.data(), s.size());
    s.push(crc, 15);
    int before = 0, after = 0;
    s.countStuff(s.size(), s.size(), before, after);
    out.nominal_bits = s.size() + before + kClassicTrailerBits;
    return out;
  }
  const bool brs = (frame.raw.flags & CANFD_BRS) != 0;
  s.push(0, 1);  // SOF
  if (ext) {
    s.push(id >> 18, 11);
    s.push(1, 1);  // SRR
    s.push(1, 1);  // IDE
    s.push(id & 0x3FFFF, 18);
  } else {
    s.push(id, 11);
  }
  s.push(0, 1);            // RRS
  if (!ext) s.push(0, 1);  // IDE
  s.push(1, 1);            // FDF
  s.push(0, 1);            // res
  s.push(brs ? 1 : 0, 1);  // BRS: the data phase starts after it
  const int arbitration_end = s.size();
  s.push((frame.raw.flags & CANFD_ESI) ? 1 : 0, 1);
  s.push(fdDlcForLength(len), 4);
  for (int i = 0; i < len; ++i) s.push(frame.raw.data[i], 8);
  int before = 0, after = 0;
  s.countStuff(s.size(), arbitration_end, before, after);
  // Stuff count (4 bits) and CRC-17 (<= 16 bytes) or CRC-21 with a fixed stuff bit before the
  // stuff count and after every 4 bits.
  const int crc_bits = len > 16 ? 21 : 17;
  const int fixed_region = 4 + crc_bits;
  const int fixed_stuff = (fixed_region + 3) / 4;
  const int data_phase = (s.size() - arbitration_end) + after + fixed_region + fixed_stuff;
  const int nominal_phase = arbitration_end + before + kFdNominalTrailerBits;
  if (brs) {
    out.nominal_bits = nominal_phase;
    out.data_bits = data_phase;
  } else {
    out.nominal_bits = nominal_phase + data_phase;
  }
  return out;
}

FrameBits worstCaseFrameBits(std::uint8_t len, bool extended, bool fd, bool bit_rate_switch) {
  FrameBits out;
  if (!fd) {
    // g: SOF..CRC bits subject to stuffing besides the data: 34 standard, 54 extended.
    const int g = extended ? 54 : 34;
    const int stuffable = g + 8 * len;
    out.nominal_bits = stuffable + kClassicTrailerBits + (stuffable - 1) / 4;
    return out;
  }
  const std::uint8_t wire_len = fdLengthForDlc(fdDlcForLength(len));
  const int arbitration = extended ? 36 : 17;  // SOF..BRS
  const int data = 1 + 4 + 8 * wire_len;       // ESI, DLC, data
  const int total_stuff = (arbitration + data - 1) / 4;
  // Stuff bits in the slow phase cost most: give it as many as it can hold.
  const int arbitration_stuff = (arbitration - 1) / 4;
  const int data_stuff = total_stuff - arbitration_stuff;
  const int crc_bits = wire_len > 16 ? 21 : 17;
  const int fixed_region = 4 + crc_bits;
  const int fixed_stuff = (fixed_region + 3) / 4;
  const int nominal_phase = arbitration + arbitration_stuff + kFdNominalTrailerBits;
  const int data_phase = data + data_stuff + fixed_region + fixed_stuff;
  if (bit_rate_switch) {
    out.nominal_bits = nominal_phase;
    out.data_bits = data_phase;
  } else {
    out.nominal_bits = nominal_phase + data_phase;
  }
  return out;
}

}  // namespace ius::can
