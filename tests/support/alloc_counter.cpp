#include "support/alloc_counter.hpp"

#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>

namespace {
// Per-thread, so allocations by other threads (loggers, test runner) are not charged to the scope.
thread_local std::size_t t_allocations = 0;
thread_local int t_active_counters = 0;

// The census: a fixed table (no allocation inside the allocator), filled lock-free.
struct CensusSlot {
  std::atomic<long> tid{0};
  std::atomic<std::size_t> allocations{0};
};
std::atomic<bool> g_census_active{false};
CensusSlot g_census[ius::testing::AllocationCensus::kMaxThreads];
std::atomic<int> g_census_threads{0};
std::atomic<std::size_t> g_census_overflow{0};
std::atomic<int> g_census_generation{0};
thread_local int t_census_slot = -1;
thread_local int t_census_generation = -1;  // the census its slot belongs to

void noteCensus() {
  const int generation = g_census_generation.load(std::memory_order_relaxed);
  if (t_census_slot < 0 || t_census_generation != generation) {
    t_census_generation = generation;
    t_census_slot = -1;
    const int slot = g_census_threads.fetch_add(1);
    if (slot >= ius::testing::AllocationCensus::kMaxThreads) {
      g_census_overflow.fetch_add(1);
      return;
    }
    g_census[slot].tid.store(static_cast<long>(::syscall(SYS_gettid)));
    t_census_slot = slot;
  }
  g_census[t_census_slot].allocations.fetch_add(1, std::memory_order_relaxed);
}

inline void noteAllocation() {
  if (t_active_counters > 0) ++t_allocations;
  if (g_census_active.load(std::memory_order_relaxed)) noteCensus();
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// Declared here: GCC's libasan and libtsan provide it, but Debian ships the header only with clang.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void onSanitizerMalloc(const volatile void*, std::size_t) {
  noteAllocation();
}
void onSanitizerFree(const volatile void*) {}
const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(onSanitizerMalloc, onSanitizerFree);
}  // namespace

#else
// glibc's real allocator entry points; our definitions below take precedence over libc's.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  noteAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  noteAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) {
  noteAllocation();
  return __libc_realloc(ptr, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  noteAllocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  noteAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  noteAllocation();
  void* ptr = __libc_memalign(alignment, size);
  if (ptr == nullptr) return 12;  // ENOMEM
  *out = ptr;
  return 0;
}
}
#endif

namespace ius::testing {

AllocationCensus::AllocationCensus() {
  for (auto& slot : g_census) {
    slot.tid.store(0);
    slot.allocations.store(0);
  }
  g_census_threads.store(0);
  g_census_overflow.store(0);
  g_census_generation.fetch_add(1);
  g_census_active.store(true);
}
AllocationCensus::~AllocationCensus() {
  g_census_active.store(false);
}
int AllocationCensus::threadCount() const {
  return std::min(g_census_threads.load(), kMaxThreads);
}
AllocationCensus::Entry AllocationCensus::entry(int i) const {
  return {g_census[i].tid.load(), g_census[i].allocations.load()};
}
std::size_t AllocationCensus::allocationsOf(long tid) const {
  for (int i = 0; i < threadCount(); ++i) {
    if (g_census[i].tid.load() == tid) return g_census[i].allocations.load();
  }
  return 0;
}
std::size_t AllocationCensus::overflow() const {
  return g_census_overflow.load();
}

AllocationCounter::AllocationCounter() : start_(t_allocations) {
  ++t_active_counters;
}
AllocationCounter::~AllocationCounter() {
  --t_active_counters;
}
std::size_t AllocationCounter::count() const {
  return t_allocations - start_;
}

}  // namespace ius::testing
