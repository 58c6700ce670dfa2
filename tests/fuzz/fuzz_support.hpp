#pragma once
// Shared helpers of the libFuzzer targets: reading typed fields from the fuzz input, CAN frames
// decoded from it, an in-memory CAN port pair and a scratch directory. Each target defines
// LLVMFuzzerTestOneInput; what a target finds is replayed through the same entry point by a Catch2
// test in tests/regression (gcc, the normal and the ASan builds).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/can/can_frame.hpp"
#include "drivers/can/can_port.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace ius::fuzz {

// Consumes the input front to back; reads past the end give zeros.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return at_ >= size_; }
  std::size_t remaining() const { return empty() ? 0 : size_ - at_; }
  std::uint8_t u8() { return empty() ? 0 : data_[at_++]; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return u16() | (static_cast<std::uint32_t>(u16()) << 16); }
  void bytes(std::uint8_t* out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) out[i] = u8();
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

// One frame as a port can deliver it (the kernel bounds the length: 8 classical, 64 FD):
// flags (bit 0 FD, 1 extended id, 2 remote, 3 error, 4 BRS), id (u32), length, payload.
inline can::Frame readFrame(ByteReader& in) {
  can::Frame frame;
  const std::uint8_t flags = in.u8();
  const std::uint32_t id = in.u32();
  frame.fd = (flags & 0x01) != 0;
  const bool extended = (flags & 0x02) != 0;
  frame.raw.can_id = extended ? ((id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (id & CAN_SFF_MASK);
  if (flags & 0x04) frame.raw.can_id |= CAN_RTR_FLAG;
  if (flags & 0x08) frame.raw.can_id |= CAN_ERR_FLAG;
  if (frame.fd && (flags & 0x10)) frame.raw.flags = CANFD_BRS;
  const std::uint8_t max_len = frame.fd ? can::kFdMaxLen : can::kClassicMaxLen;
  frame.raw.len = static_cast<std::uint8_t>(in.u8() % (max_len + 1));
  in.bytes(frame.raw.data, frame.raw.len);
  return frame;
}

// A port whose receive queue the target fills; what is sent goes to every connected peer (an
// in-memory bus without arbitration or timing) or away.
class QueuePort final : public can::Port {
 public:
  explicit QueuePort(bool fd) : fd_(fd) {}
  void connect(QueuePort* peer) { peers_.push_back(peer); }
  void inject(const can::Frame& frame) {
    if (rx_.size() < kMaxQueued) rx_.push_back(frame);
  }
  can::SendStatus send(const can::Frame& frame) override {
    if (!can::isTransmittable(frame) || (frame.fd && !fd_)) return can::SendStatus::kInvalidFrame;
    ++sent_;
    for (QueuePort* peer : peers_) peer->inject(frame);
    return can::SendStatus::kOk;
  }
  bool receive(can::Frame& frame) override {
    if (rx_.empty()) return false;
    frame = rx_.front();
    rx_.pop_front();
    return true;
  }
  can::PortStatistics statistics() const override { return {}; }
  can::BusState state() const override { return bus_state_; }
  void setState(can::BusState state) { bus_state_ = state; }
  bool fdEnabled() const override { return fd_; }
  const char* name() const override { return "fuzz"; }
  std::uint64_t sent() const { return sent_; }

 private:
  static constexpr std::size_t kMaxQueued = 4096;
  bool fd_;
  std::vector<QueuePort*> peers_;
  std::deque<can::Frame> rx_;
  std::uint64_t sent_ = 0;
  can::BusState bus_state_ = can::BusState::kErrorActive;
};

// A directory of this process, made once and removed at exit.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "ius-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    static std::filesystem::path removed_at_exit = pattern;
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(removed_at_exit, ignored);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

inline void writeFile(const std::filesystem::path& path, const std::uint8_t* data,
                      std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace ius::fuzz
