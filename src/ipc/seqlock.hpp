#pragma once
// A single-writer sequence lock over a trivially copyable value, placeable in shared memory.
// The writer is wait-free (two counter stores around the copy), so the RT thread can publish
// every cycle; readers retry when the counter was odd or changed during their copy, so a reader
// never returns a torn value. The payload is held in relaxed atomic 64-bit words: a racing read
// is then defined behaviour in C++ (no data race on plain memory), and on x86-64/aarch64 these
// compile to plain loads and stores.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace ius::ipc {

template <typename T>
class SeqLock {
  static_assert(std::is_trivially_copyable_v<T>, "SeqLock holds trivially copyable values");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free,
                "64-bit atomics must be lock-free to live in shared memory");

 public:
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

  // Writer only. Never blocks, never allocates.
  void write(const T& value) noexcept {
    std::uint64_t words[kWords] = {};
    std::memcpy(words, &value, sizeof(T));
    const std::uint64_t sequence = sequence_.load(std::memory_order_relaxed);
    sequence_.store(sequence + 1, std::memory_order_relaxed);  // odd: write in progress
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_relaxed);
    sequence_.store(sequence + 2, std::memory_order_release);  // even: consistent
  }

  // One attempt: true and `out` filled if no write overlapped the copy.
  bool tryRead(T& out) const noexcept {
    const std::uint64_t before = sequence_.load(std::memory_order_acquire);
    if (before & 1u) return false;
    std::uint64_t words[kWords];
    for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (sequence_.load(std::memory_order_relaxed) != before) return false;
    std::memcpy(&out, words, sizeof(T));
    return true;
  }

  // Retries up to `attempts` times; false if the writer kept overlapping (or never wrote: the
  // caller checks writeCount()).
  bool read(T& out, int attempts = 1000) const noexcept {
    for (int i = 0; i < attempts; ++i) {
      if (tryRead(out)) return true;
    }
    return false;
  }

  // Completed writes so far.
  std::uint64_t writeCount() const noexcept {
    return sequence_.load(std::memory_order_acquire) / 2;
  }

 private:
  alignas(64) std::atomic<std::uint64_t> sequence_{0};
  std::atomic<std::uint64_t> words_[kWords] = {};
};

}  // namespace ius::ipc
