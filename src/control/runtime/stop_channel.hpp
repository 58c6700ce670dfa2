#pragma once
// The stop path that no queue, flood or slow client can delay: the command server (or a signal
// handler) bumps `requested`; the RT loop reads it at the top of every cycle, before the command
// queue, starts the category-1 stop and publishes the request it has applied in `applied`.
// Lock-free and async-signal-safe on both sides.
#include <atomic>
#include <cstdint>

namespace ius::runtime {

struct StopChannel {
  std::atomic<std::uint64_t> requested{0};
  std::atomic<std::uint64_t> applied{0};

  // Any thread or a signal handler. Returns the request's number (wait for applied >= it).
  std::uint64_t request() noexcept { return requested.fetch_add(1, std::memory_order_acq_rel) + 1; }
  // RT: true once per new request; marks it applied (the caller has started the stop).
  bool takeRequest() noexcept {
    const std::uint64_t r = requested.load(std::memory_order_acquire);
    if (r == applied.load(std::memory_order_relaxed)) return false;
    applied.store(r, std::memory_order_release);
    return true;
  }
};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

}  // namespace ius::runtime
