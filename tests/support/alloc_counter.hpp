#pragma once
// Counts heap allocations made by the current thread while a counter is alive.
// Every path into the allocator is seen: operator new, malloc, calloc, realloc and the aligned
// variants (Eigen calls malloc directly). Under AddressSanitizer the sanitizer's allocator hooks
// are used instead, since ASan owns malloc there.
#include <cstddef>
#include <utility>

namespace ius::testing {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  // Allocations made on this thread since construction.
  std::size_t count() const;

 private:
  std::size_t start_;
};

// Runs `work` and returns how many heap allocations it made on this thread.
template <typename Work>
std::size_t countAllocations(Work&& work) {
  AllocationCounter counter;
  std::forward<Work>(work)();
  return counter.count();
}

}  // namespace ius::testing
