#pragma once
// A bounded lock-free single-producer single-consumer ring. The storage is allocated once at
// construction (non-RT); tryPush/tryPop never allocate, block or throw, so either end may be
// the RT thread. Capacity is rounded up to a power of two; head and tail sit on their own cache
// lines so producer and consumer do not false-share.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>

namespace ius::runtime {

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "ring slots are copied, never constructed");

 public:
  explicit SpscRing(std::size_t capacity)
      : mask_(roundUp(capacity) - 1), slots_(new T[mask_ + 1]) {}

  std::size_t capacity() const noexcept { return mask_ + 1; }

  // Producer only. False when full (the caller counts the drop).
  bool tryPush(const T& value) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ > mask_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ > mask_) return false;
    }
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. False when empty.
  bool tryPop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (tail == cached_head_) return false;
    }
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Either side; exact only when the other side is idle.
  std::size_t sizeApprox() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) -
                                    tail_.load(std::memory_order_acquire));
  }

 private:
  static std::size_t roundUp(std::size_t n) {
    std::size_t power = 1;
    while (power < n) power <<= 1;
    return power < 2 ? 2 : power;
  }

  const std::size_t mask_;
  std::unique_ptr<T[]> slots_;
  alignas(64) std::atomic<std::uint64_t> head_{0};  // next slot the producer writes
  std::uint64_t cached_tail_ = 0;                   // producer's copy of tail_
  alignas(64) std::atomic<std::uint64_t> tail_{0};  // next slot the consumer reads
  std::uint64_t cached_head_ = 0;                   // consumer's copy of head_
};

}  // namespace ius::runtime
