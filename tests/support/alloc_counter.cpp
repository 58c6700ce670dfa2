#include "support/alloc_counter.hpp"

#include <cstdlib>

namespace {
// Per-thread, so allocations by other threads (loggers, test runner) are not charged to the scope.
thread_local std::size_t t_allocations = 0;
thread_local int t_active_counters = 0;

inline void noteAllocation() {
  if (t_active_counters > 0) ++t_allocations;
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Declared here: GCC's libasan provides it, but Debian ships the header only with clang.
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t), void (*free_hook)(const volatile void*));

namespace {
void onSanitizerMalloc(const volatile void*, std::size_t) { noteAllocation(); }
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

AllocationCounter::AllocationCounter() : start_(t_allocations) { ++t_active_counters; }
AllocationCounter::~AllocationCounter() { --t_active_counters; }
std::size_t AllocationCounter::count() const { return t_allocations - start_; }

}  // namespace ius::testing
