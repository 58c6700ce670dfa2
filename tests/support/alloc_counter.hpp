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

// Every thread's allocations while a census is alive, attributed by kernel thread id: what a
// process's threads allocate while its RT loop runs. One census at a time.
class AllocationCensus {
 public:
  struct Entry {
    long tid = 0;
    std::size_t allocations = 0;
  };
  static constexpr int kMaxThreads = 64;  // threads past this are counted in `overflow()`

  AllocationCensus();
  ~AllocationCensus();
  AllocationCensus(const AllocationCensus&) = delete;
  AllocationCensus& operator=(const AllocationCensus&) = delete;

  // The threads that allocated, in the order they first did, and their counts so far.
  int threadCount() const;
  Entry entry(int i) const;
  std::size_t allocationsOf(long tid) const;  // 0 for a thread that never allocated
  std::size_t overflow() const;
};

// Runs `work` and returns how many heap allocations it made on this thread.
template <typename Work>
std::size_t countAllocations(Work&& work) {
  AllocationCounter counter;
  std::forward<Work>(work)();
  return counter.count();
}

}  // namespace ius::testing
