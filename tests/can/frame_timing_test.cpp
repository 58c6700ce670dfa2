// Frame bit counts: the worst-case bound against hand calculation and against the exact
// bit-level encoder over every standard id with every one-byte payload.
#include <catch2/catch.hpp>

#include <random>

#include "drivers/can/frame_timing.hpp"

using namespace ius::can;

TEST_CASE("worst-case classical frame lengths match the hand calculation", "[can][timing]") {
  // 8s + g + 13 + floor((g + 8s - 1) / 4), g = 34 standard / 54 extended (Davis et al. 2007).
  CHECK(worstCaseFrameBits(8, false, false, false).nominal_bits == 64 + 34 + 13 + 24);  // 135
  CHECK(worstCaseFrameBits(0, false, false, false).nominal_bits == 34 + 13 + 8);        // 55
  CHECK(worstCaseFrameBits(4, false, false, false).nominal_bits == 32 + 34 + 13 + 16);  // 95
  CHECK(worstCaseFrameBits(1, false, false, false).nominal_bits == 8 + 34 + 13 + 10);   // 65
  CHECK(worstCaseFrameBits(8, true, false, false).nominal_bits == 64 + 54 + 13 + 29);   // 160
  // 135 bits at 1 Mbit/s: 135 us, the REFERENCES figure of at most 7,407 frames/s.
  CHECK(worstCaseFrameBits(8, false, false, false).durationNs(BitRates{1000000, 0}) == 135000);
}

TEST_CASE("worst-case CAN FD frame splits phases as hand-computed", "[can][timing]") {
  // 12 bytes, standard id, BRS: arbitration 17 bits + floor(16/4) = 4 stuff + 13 trailer = 34
  // nominal; data phase ESI+DLC+96 = 101 bits, floor((17+101-1)/4) - 4 = 25 stuff, stuff count 4
  // + CRC-17 + 6 fixed stuff bits = 153 data bits.
  const FrameBits fd12 = worstCaseFrameBits(12, false, true, true);
  CHECK(fd12.nominal_bits == 34);
  CHECK(fd12.data_bits == 101 + 25 + 4 + 17 + 6);
  CHECK(fd12.durationNs(BitRates{1000000, 5000000}) == 34000 + 30600);
  // Without BRS everything is at the nominal rate.
  const FrameBits slow = worstCaseFrameBits(12, false, true, false);
  CHECK(slow.nominal_bits == fd12.nominal_bits + fd12.data_bits);
  CHECK(slow.data_bits == 0);
  // 20 bytes use CRC-21 (7 fixed stuff bits).
  const FrameBits fd20 = worstCaseFrameBits(20, false, true, true);
  CHECK(fd20.data_bits == (1 + 4 + 160) + ((17 + 165 - 1) / 4 - 4) + 4 + 21 + 7);
}

TEST_CASE("CRC-15 remainder of a frame followed by its CRC is zero", "[can][timing]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::uint8_t bits[128];
    const int n = 19 + static_cast<int>(rng() % 64);
    for (int i = 0; i < n; ++i) bits[i] = rng() & 1u;
    const std::uint16_t crc = crc15(bits, n);
    for (int i = 0; i < 15; ++i) bits[n + i] = (crc >> (14 - i)) & 1u;
    REQUIRE(crc15(bits, n + 15) == 0);
  }
}

TEST_CASE("exact stuffing never exceeds the worst case and reaches it closely", "[can][timing]") {
  const int bound = worstCaseFrameBits(1, false, false, false).nominal_bits;
  const int unstuffed = 34 + 8 + 13;
  int max_seen = 0, min_seen = 1000;
  for (std::uint32_t id = 0; id <= 0x7FF; ++id) {
    for (int byte = 0; byte < 256; ++byte) {
      const std::uint8_t d[1] = {static_cast<std::uint8_t>(byte)};
      const int bits = exactFrameBits(makeFrame(id, d)).nominal_bits;
      max_seen = std::max(max_seen, bits);
      min_seen = std::min(min_seen, bits);
    }
  }
  CHECK(max_seen <= bound);
  CHECK(min_seen >= unstuffed);
  CHECK(max_seen >= bound - 4);  // the bound is nearly attained (it ignores the CRC's constraint)
  // RTR, IDE, r0 and DLC 0001 put six dominant bits in a row: every one-byte data frame
  // carries at least that one stuff bit, and some carry no other.
  CHECK(min_seen == unstuffed + 1);
  // All-zero data is stuffed heavily: id 0, 8 zero bytes.
  const std::uint8_t zeros[8] = {};
  const int z = exactFrameBits(makeFrame(0, zeros)).nominal_bits;
  CHECK(z > 64 + 34 + 13 + 15);
  CHECK(z <= worstCaseFrameBits(8, false, false, false).nominal_bits);
}

TEST_CASE("exact FD frame time stays within the FD worst case", "[can][timing]") {
  std::mt19937 rng(3);
  const BitRates rates{1000000, 5000000};
  for (int trial = 0; trial < 2000; ++trial) {
    std::uint8_t d[64];
    const std::uint8_t lengths[] = {0, 4, 8, 12, 16, 20, 32, 64};
    const std::uint8_t len = lengths[rng() % 8];
    for (int i = 0; i < len; ++i) d[i] = (rng() % 3 == 0) ? 0 : static_cast<std::uint8_t>(rng());
    const Frame f = makeFdFrame(rng() & 0x7FF, std::span<const std::uint8_t>(d, len));
    const FrameBits exact = exactFrameBits(f);
    const FrameBits worst = worstCaseFrameBits(len, false, true, true);
    REQUIRE(exact.durationNs(rates) <= worst.durationNs(rates));
    REQUIRE(exact.data_bits >= 1 + 4 + 8 * len + 4 + 17);
  }
}
