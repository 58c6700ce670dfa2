#pragma once
// The stop path that no queue, flood or slow client can delay: the command server (or a signal
// handler) bumps `requested`; the RT loop reads it at the top of every cycle, before the command
// queue, latches the category-1 stop and then publishes the request it has applied in `applied`.
// Lock-free and async-signal-safe on both sides.
#include <atomic>
#include <cstdint>

namespace ius::runtime {

struct StopChannel {
  std::atomic<std::uint64_t> requested{0};
  std::atomic<std::uint64_t> applied{0};

  // Any thread or a signal handler. Returns the request's number (wait for applied >= it).
  std::uint64_t request() noexcept { return requested.fetch_add(1, std::memory_order_acq_rel) + 1; }
  // RT, at the top of a cycle: the newest request, to compare with what was applied.
  std::uint64_t newestRequest() const noexcept { return requested.load(std::memory_order_acquire); }
  // RT, after the cycle that latched the stop: requests up to `request` are applied.
  void markApplied(std::uint64_t request) noexcept {
    applied.store(request, std::memory_order_release);
  }
};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

}  // namespace ius::runtime
