#include "control/runtime/ring_logger.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <system_error>

namespace ius::runtime {

namespace {

std::string defaultRunId() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%dT%H%M%SZ", &utc);
  return std::string(stamp) + "-" + std::to_string(::getpid());
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return stamp;
}

void validate(const LogFileOptions& options) {
  if (options.max_file_bytes != 0 && options.max_file_bytes < kMinLogFileBytes) {
    throw std::invalid_argument("log max_file_bytes = " + std::to_string(options.max_file_bytes) +
                                ": expected 0 (no rotation) or at least " +
                                std::to_string(kMinLogFileBytes));
  }
  if (options.keep_files < 0) {
    throw std::invalid_argument("log keep_files = " + std::to_string(options.keep_files) +
                                ": expected 0 or more");
  }
  if (options.poll_interval_ms < 1) {
    throw std::invalid_argument(
        "log poll_interval_ms = " + std::to_string(options.poll_interval_ms) + ": expected >= 1");
  }
  if (options.run_id.find_first_of("\r\n") != std::string::npos) {
    throw std::invalid_argument("log run_id = '" + options.run_id + "': must be one line");
  }
}

}  // namespace

std::filesystem::path rotatedLogPath(const std::filesystem::path& path, int index) {
  return std::filesystem::path(path.string() + "." + std::to_string(index));
}

RingLogger::RingLogger(std::size_t capacity) : ring_(capacity) {}

RingLogger::~RingLogger() {
  if (running_.load() || file_ != nullptr) stop();
}

int formatLogRecord(const LogRecord& record, char* buffer, std::size_t size) noexcept {
  int used = std::snprintf(buffer, size, "%lld %llu %u", static_cast<long long>(record.time_ns),
                           static_cast<unsigned long long>(record.cycle), record.kind);
  const std::uint32_t count = record.count > LogRecord::kValues ? LogRecord::kValues : record.count;
  for (std::uint32_t i = 0; i < count && used > 0 && static_cast<std::size_t>(used) < size; ++i) {
    used += std::snprintf(buffer + used, size - static_cast<std::size_t>(used), " %.9g",
                          record.values[i]);
  }
  return used;
}

std::size_t RingLogger::drainTo(std::FILE* file, std::size_t max_records) {
  std::size_t written = 0;
  LogRecord record;
  char line[512];
  while (written < max_records && ring_.tryPop(record)) {
    formatLogRecord(record, line, sizeof(line));
    std::fputs(line, file);
    std::fputc('\n', file);
    ++written;
  }
  written_.fetch_add(written, std::memory_order_relaxed);
  return written;
}

void RingLogger::writeHeader(const char* what) {
  if (file_ == nullptr) return;
  const int length = std::fprintf(file_, "# run %s %s %s pid %d\n# time_ns cycle kind values...\n",
                                  run_id_.c_str(), what, utcNow().c_str(), ::getpid());
  if (length > 0) file_bytes_ += static_cast<std::uint64_t>(length);
}

void RingLogger::rotate() {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  std::error_code error;
  if (options_.keep_files == 0) {
    std::filesystem::remove(path_, error);
  } else {
    // <log>.K-1 -> <log>.K ... <log> -> <log>.1; rename replaces the oldest.
    for (int index = options_.keep_files - 1; index >= 1; --index) {
      std::filesystem::rename(rotatedLogPath(path_, index), rotatedLogPath(path_, index + 1),
                              error);
    }
    std::filesystem::rename(path_, rotatedLogPath(path_, 1), error);
  }
  file_bytes_ = 0;
  file_ = std::fopen(path_.c_str(), "a");
  if (file_ == nullptr) {
    std::fprintf(stderr, "warning: RT log '%s' cannot be reopened after rotation: %s\n",
                 path_.c_str(), std::strerror(errno));
    return;
  }
  rotations_.fetch_add(1, std::memory_order_relaxed);
}

void RingLogger::writeLine(const char* line, std::size_t length) {
  if (options_.max_file_bytes != 0 && file_bytes_ > 0 &&
      file_bytes_ + length > options_.max_file_bytes) {
    rotate();
    writeHeader("continued");
  }
  if (file_ == nullptr) return;
  if (std::fwrite(line, 1, length, file_) == length) file_bytes_ += length;
}

std::size_t RingLogger::drainToLog() {
  // Drops counted before this pass happened while the ring was full, i.e. after the records
  // it holds now: the note goes after them.
  const std::uint64_t dropped_before = dropped_.load(std::memory_order_relaxed);
  std::size_t written = 0;
  LogRecord record;
  char line[512];
  while (ring_.tryPop(record)) {
    int length = formatLogRecord(record, line, sizeof(line) - 1);
    if (length < 0) continue;
    if (static_cast<std::size_t>(length) > sizeof(line) - 2) length = sizeof(line) - 2;
    line[length] = '\n';
    writeLine(line, static_cast<std::size_t>(length) + 1);
    ++written;
  }
  written_.fetch_add(written, std::memory_order_relaxed);
  if (dropped_before > dropped_reported_) {
    const int length =
        std::snprintf(line, sizeof(line), "# dropped %llu records here (ring full), %llu in all\n",
                      static_cast<unsigned long long>(dropped_before - dropped_reported_),
                      static_cast<unsigned long long>(dropped_before));
    writeLine(line, static_cast<std::size_t>(length));
    dropped_reported_ = dropped_before;
  }
  return written;
}

void RingLogger::start(const std::filesystem::path& path, int poll_interval_ms) {
  LogFileOptions options;
  options.poll_interval_ms = poll_interval_ms;
  start(path, options);
}

void RingLogger::start(const std::filesystem::path& path, const LogFileOptions& options) {
  if (running_.load()) throw std::runtime_error("logger already started");
  validate(options);
  options_ = options;
  path_ = path;
  run_id_ = options.run_id.empty() ? defaultRunId() : options.run_id;
  rotations_.store(0);
  dropped_reported_ = dropped_.load();
  // Append: a restart must never destroy the previous run's records.
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr) {
    throw std::runtime_error("log file '" + path.string() +
                             "' cannot be opened: " + std::strerror(errno));
  }
  std::error_code error;
  const auto existing = std::filesystem::file_size(path, error);
  file_bytes_ = error ? 0 : existing;
  if (options_.max_file_bytes != 0 && file_bytes_ >= options_.max_file_bytes) rotate();
  writeHeader("started");
  running_.store(true);
  drain_ = std::thread([this] {
    while (running_.load(std::memory_order_acquire)) {
      if (drainToLog() == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(options_.poll_interval_ms));
      }
    }
  });
}

LoggerTotals RingLogger::stop() {
  running_.store(false, std::memory_order_release);
  if (drain_.joinable()) drain_.join();
  if (file_ != nullptr) {
    drainToLog();
    const LoggerTotals final_totals = totals();
    // The trailer goes through writeLine too, so no file passes max_file_bytes.
    char line[512];
    int length = std::snprintf(
        line, sizeof(line), "# run %s ended %s: %llu records written, %llu rotations\n",
        run_id_.c_str(), utcNow().c_str(), static_cast<unsigned long long>(final_totals.written),
        static_cast<unsigned long long>(final_totals.rotations));
    writeLine(line, static_cast<std::size_t>(length));
    length =
        std::snprintf(line, sizeof(line), "# dropped %llu of %llu records (ring capacity %zu)\n",
                      static_cast<unsigned long long>(final_totals.dropped),
                      static_cast<unsigned long long>(final_totals.dropped + final_totals.logged),
                      ring_.capacity());
    writeLine(line, static_cast<std::size_t>(length));
    if (file_ != nullptr) {
      std::fclose(file_);
      file_ = nullptr;
    }
  }
  const LoggerTotals result = totals();
  if (result.dropped > 0) {
    std::fprintf(stderr, "warning: RT logger dropped %llu of %llu records (ring full)\n",
                 static_cast<unsigned long long>(result.dropped),
                 static_cast<unsigned long long>(result.dropped + result.logged));
  }
  return result;
}

LoggerTotals RingLogger::totals() const noexcept {
  return {logged_.load(std::memory_order_relaxed), written_.load(std::memory_order_relaxed),
          dropped_.load(std::memory_order_relaxed), rotations_.load(std::memory_order_relaxed)};
}

}  // namespace ius::runtime
