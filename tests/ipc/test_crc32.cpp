#include <catch2/catch.hpp>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "ipc/crc32.hpp"

namespace {

// Bit-at-a-time reference straight from the polynomial definition.
std::uint32_t crc32Reference(const unsigned char* data, std::size_t size) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ ((crc & 1u) ? 0xEDB88320u : 0u);
  }
  return ~crc;
}

}  // namespace

TEST_CASE("crc32 matches the standard check values", "[ipc][crc32]") {
  const std::string check = "123456789";
  CHECK(ius::ipc::crc32(check.data(), check.size()) == 0xCBF43926u);
  CHECK(ius::ipc::crc32(nullptr, 0) == 0u);
  const std::string fox = "The quick brown fox jumps over the lazy dog";
  CHECK(ius::ipc::crc32(fox.data(), fox.size()) == 0x414FA339u);
}

TEST_CASE("crc32 slicing-by-8 equals the bitwise reference and chains", "[ipc][crc32]") {
  std::mt19937 random(7);
  for (std::size_t size : {1u, 7u, 8u, 9u, 63u, 64u, 1000u, 4097u}) {
    std::vector<unsigned char> bytes(size);
    for (auto& b : bytes) b = static_cast<unsigned char>(random());
    const std::uint32_t whole = ius::ipc::crc32(bytes.data(), size);
    CHECK(whole == crc32Reference(bytes.data(), size));
    const std::size_t split = size / 3;
    const std::uint32_t first = ius::ipc::crc32(bytes.data(), split);
    CHECK(ius::ipc::crc32(bytes.data() + split, size - split, first) == whole);
    // Any single flipped bit changes the CRC.
    bytes[size / 2] ^= 0x10;
    CHECK(ius::ipc::crc32(bytes.data(), size) != whole);
  }
}
