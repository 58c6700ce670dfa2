#pragma once
// The RT thread's logger: it pushes fixed-size records into a lock-free SPSC ring; a non-RT
// drain thread writes them to a text file. When the ring is full the record is dropped and
// counted; the drain thread writes a "# dropped" line where the gap is, the count is in the
// file's trailer, returned by stop() and printed, never silent.
//
// The file is crash evidence, so a start never destroys it: it is opened for appending and each
// run starts with a "# run <id> ..." header line. It rotates by size: when the next line would
// take the file past LogFileOptions::max_file_bytes it is renamed to <log>.1 (older ones shift
// to <log>.2 .. <log>.K, the oldest beyond keep_files is deleted) and a new <log> continues with
// a "# run <id> continued" header. All file I/O, rotation included, runs on the drain thread;
// log() stays wait-free and allocation-free.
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
  std::uint64_t logged = 0;     // accepted into the ring
  std::uint64_t written = 0;    // drained to the file
  std::uint64_t dropped = 0;    // refused because the ring was full
  std::uint64_t rotations = 0;  // times the file was rotated by size this run
};

struct LogFileOptions {
  // A file is rotated before a line would take it past this size; 0: never rotate. At 170 B a
  // cycle and 1 kHz, 64 MiB is about 6.5 minutes of a run.
  std::uint64_t max_file_bytes = 64ull << 20;
  // Rotated files kept: <log>.1 (newest) .. <log>.keep_files; 0 keeps only the current file.
  int keep_files = 8;
  // Written in every header line; empty: "<UTC start time>-<pid>", e.g. 20240501T101500Z-4242.
  std::string run_id;
  // The drain thread's sleep when the ring is empty.
  int poll_interval_ms = 10;
};

// The smallest max_file_bytes accepted (besides 0): room for headers and a few records.
inline constexpr std::uint64_t kMinLogFileBytes = 4096;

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

  // Non-RT: opens `path` for appending (rotating it first if it is already at the size limit),
  // writes the run header and starts the drain thread. Throws std::invalid_argument naming the
  // option and its value for bad options, std::runtime_error naming the path if it cannot be
  // opened.
  void start(const std::filesystem::path& path, const LogFileOptions& options);
  // The defaults of LogFileOptions with this poll interval.
  void start(const std::filesystem::path& path, int poll_interval_ms = 10);
  // Stops the drain thread after a final drain, appends "# dropped N of M records" and closes.
  LoggerTotals stop();

  // Drains up to `max_records` into `file` (consumer side, no rotation). Returns the number
  // written.
  std::size_t drainTo(std::FILE* file, std::size_t max_records = SIZE_MAX);

  LoggerTotals totals() const noexcept;
  std::size_t capacity() const noexcept { return ring_.capacity(); }
  // The run id in this run's header lines (set by start()).
  const std::string& runId() const noexcept { return run_id_; }

 private:
  std::size_t drainToLog();
  void writeLine(const char* line, std::size_t length);
  void writeHeader(const char* what);
  void rotate();

  SpscRing<LogRecord> ring_;
  std::atomic<std::uint64_t> logged_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> rotations_{0};
  std::FILE* file_ = nullptr;
  std::filesystem::path path_;
  LogFileOptions options_;
  std::string run_id_;
  std::uint64_t file_bytes_ = 0;        // size of the current file (drain thread)
  std::uint64_t dropped_reported_ = 0;  // drops already noted in the file (drain thread)
  std::thread drain_;
  std::atomic<bool> running_{false};
};

// "<time_ns> <cycle> <kind> v0 v1 ..." (the file format, one record per line).
int formatLogRecord(const LogRecord& record, char* buffer, std::size_t size) noexcept;

// <log>.<index>: the name of a rotated file (index >= 1, 1 the newest).
std::filesystem::path rotatedLogPath(const std::filesystem::path& path, int index);

}  // namespace ius::runtime
