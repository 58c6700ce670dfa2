#include "control/runtime/ring_logger.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace ius::runtime {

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

void RingLogger::start(const std::filesystem::path& path, int poll_interval_ms) {
  if (running_.load()) throw std::runtime_error("logger already started");
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("log file '" + path.string() +
                             "' cannot be opened: " + std::strerror(errno));
  }
  std::fputs("# time_ns cycle kind values...\n", file_);
  running_.store(true);
  drain_ = std::thread([this, poll_interval_ms] {
    while (running_.load(std::memory_order_acquire)) {
      if (drainTo(file_) == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(poll_interval_ms));
      }
    }
  });
}

LoggerTotals RingLogger::stop() {
  running_.store(false, std::memory_order_release);
  if (drain_.joinable()) drain_.join();
  if (file_ != nullptr) {
    drainTo(file_);
    const LoggerTotals final_totals = totals();
    std::fprintf(file_, "# dropped %llu of %llu records (ring capacity %zu)\n",
                 static_cast<unsigned long long>(final_totals.dropped),
                 static_cast<unsigned long long>(final_totals.dropped + final_totals.logged),
                 ring_.capacity());
    std::fclose(file_);
    file_ = nullptr;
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
          dropped_.load(std::memory_order_relaxed)};
}

}  // namespace ius::runtime
