#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF), the same
// value zlib's crc32() gives. Slicing-by-8 so a full-capacity mesh (~10 MB) is checked in a few
// milliseconds. Chainable: crc32(b, crc32(a)) == crc32(a + b).
#include <cstddef>
#include <cstdint>

namespace ius::ipc {

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t previous = 0) noexcept;

}  // namespace ius::ipc
