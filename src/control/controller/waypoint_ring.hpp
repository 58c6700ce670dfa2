#pragma once
// A fixed-capacity FIFO on std::array: pushing into a full ring is refused, never reallocated.
#include <array>
#include <cstddef>

namespace ius::controller {

template <typename T, std::size_t Capacity>
class WaypointRing {
 public:
  static constexpr std::size_t kCapacity = Capacity;

  bool push(const T& value) {
    if (size_ == Capacity) return false;
    items_[(head_ + size_) % Capacity] = value;
    ++size_;
    return true;
  }
  bool pop(T& value) {
    if (size_ == 0) return false;
    value = items_[head_];
    head_ = (head_ + 1) % Capacity;
    --size_;
    return true;
  }
  const T& back() const { return items_[(head_ + size_ + Capacity - 1) % Capacity]; }
  std::size_t size() const { return size_; }
  std::size_t free() const { return Capacity - size_; }
  bool empty() const { return size_ == 0; }
  void clear() { head_ = size_ = 0; }

 private:
  std::array<T, Capacity> items_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace ius::controller
