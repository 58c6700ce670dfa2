#pragma once
// The RT thread's logger: it pushes fixed-size records into a lock-free SPSC ring; a non-RT
// thread drains them to a text file. When the ring is full the record is dropped and counted;
// the count is written into the file, returned by stop() and printed, never silent.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "control/runtime/spsc_ring.hpp"

namespace ius::runtime {

struct LogRecord {
  static constexpr int kValues = 14;
  std::int64_t time_ns = 0;  // CLOCK_MONOTONIC
  std::uint64_t cycle = 0;
  std::uint32_t kind = 0;   // what the values are (the app's enum)
  std::uint32_t count = 0;  // values used, <= kValues
  double values[kValues] = {};
};

struct LoggerTotals {
  std::uint64_t logged = 0;   // accepted into the ring
  std::uint64_t written = 0;  // drained to the file
  std::uint64_t dropped = 0;  // refused because the ring was full
};

class RingLogger {
 public:
  explicit RingLogger(std::size_t capacity = 8192);
  ~RingLogger();
  RingLogger(const RingLogger&) = delete;
  RingLogger& operator=(const RingLogger&) = delete;

  // RT: wait-free, no allocation. False (and counted) if the ring was full.
  bool log(const LogRecord& record) noexcept {
    if (ring_.tryPush(record)) {
      logged_.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  // Non-RT: opens `path` and starts the drain thread, which wakes every `poll_interval_ms`.
  // Throws std::runtime_error naming the path if it cannot be opened.
  void start(const std::filesystem::path& path, int poll_interval_ms = 10);
  // Stops the drain thread after a final drain, appends "# dropped N of M records" and closes.
  LoggerTotals stop();

  // Drains up to `max_records` into `file` (consumer side; the drain thread uses it). Returns
  // the number written.
  std::size_t drainTo(std::FILE* file, std::size_t max_records = SIZE_MAX);

  LoggerTotals totals() const noexcept;
  std::size_t capacity() const noexcept { return ring_.capacity(); }

 private:
  SpscRing<LogRecord> ring_;
  std::atomic<std::uint64_t> logged_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> written_{0};
  std::FILE* file_ = nullptr;
  std::thread drain_;
  std::atomic<bool> running_{false};
};

// "<time_ns> <cycle> <kind> v0 v1 ..." (the file format, one record per line).
int formatLogRecord(const LogRecord& record, char* buffer, std::size_t size) noexcept;

}  // namespace ius::runtime
