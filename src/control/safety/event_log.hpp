#pragma once
// Fixed-capacity record of safety events: the newest kCapacity are kept, older ones are counted
// as dropped. Recording never allocates.
#include <array>
#include <cstddef>
#include <cstdint>

#include "control/safety/safety_types.hpp"

namespace ius::safety {

struct Event {
  std::int64_t cycle = 0;
  Watch watch = Watch::kReset;
  Reaction reaction = Reaction::kWarn;
  int index = -1;      // joint or frame index where it applies, else -1
  double value = 0.0;  // the measured value (SI units)
  double limit = 0.0;  // the limit it crossed
};

class EventLog {
 public:
  static constexpr std::size_t kCapacity = 256;

  void record(const Event& event) {
    events_[(start_ + size_) % kCapacity] = event;
    if (size_ < kCapacity) {
      ++size_;
    } else {
      start_ = (start_ + 1) % kCapacity;
      ++dropped_;
    }
  }
  std::size_t size() const { return size_; }
  // i = 0 is the oldest kept event.
  const Event& operator[](std::size_t i) const { return events_[(start_ + i) % kCapacity]; }
  const Event& newest() const { return (*this)[size_ - 1]; }
  std::size_t dropped() const { return dropped_; }
  void clear() { start_ = size_ = dropped_ = 0; }

 private:
  std::array<Event, kCapacity> events_{};
  std::size_t start_ = 0;
  std::size_t size_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace ius::safety
