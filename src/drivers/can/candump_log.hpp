#pragma once
// candump log files (can-utils `candump -l` / `log2asc` format), one frame per line:
//   (1436509052.249713) can0 123#11223344      standard id: 3 hex digits
//   (1436509052.249713) can0 12345678#DEAD     extended id: 8 hex digits
//   (1436509052.249713) can0 123#R             remote frame (R<len> when len > 0)
//   (1436509052.249713) can0 123##1AABB        CAN FD: '##', one hex flags digit (BRS 1, ESI 2)
// Error frames are written with CAN_ERR_FLAG in an 8-digit id, as candump does.
// Writing and reading files is not RT work: record from a non-RT thread or offline.
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/can/can_port.hpp"
#include "drivers/can/clock.hpp"

namespace ius::can {

struct LogEntry {
  std::string interface;
  Frame frame;  // timestamp_ns = the log's time in ns since the epoch it was written on
};

// Formats one line (without newline). timestamp_ns is split into seconds and microseconds.
std::string formatCandumpLine(const Frame& frame, std::string_view interface);
// Parses one line; returns nullopt and sets `error` (naming the problem) for a malformed line.
std::optional<LogEntry> parseCandumpLine(std::string_view line, std::string* error = nullptr);

class CandumpWriter {
 public:
  // Opens (truncates) the file; throws std::runtime_error naming the path on failure.
  explicit CandumpWriter(const std::string& path);
  ~CandumpWriter();
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;
  void write(const Frame& frame, std::string_view interface);
  void flush();
  std::size_t linesWritten() const { return lines_; }

 private:
  std::FILE* file_ = nullptr;
  std::size_t lines_ = 0;
};

// Reads a whole log; throws std::runtime_error naming the file, the line number and the problem.
std::vector<LogEntry> readCandumpFile(const std::string& path);

// A port that plays a log back: receive() yields the frames of `interface` (all when empty)
// with their original spacing on `clock`, starting at the first receive() call; when paced is
// false, as fast as they are read. send() is accepted and counted (a log cannot be written to).
class CandumpPlayerPort final : public Port {
 public:
  CandumpPlayerPort(std::vector<LogEntry> entries, std::string interface, const Clock& clock,
                    bool paced = true);
  SendStatus send(const Frame& frame) override;
  bool receive(Frame& frame) override;
  PortStatistics statistics() const override { return counters_.snapshot(); }
  bool fdEnabled() const override { return true; }
  const char* name() const override { return name_.c_str(); }
  bool finished() const { return next_ >= entries_.size(); }

 private:
  std::vector<LogEntry> entries_;
  std::string interface_;
  std::string name_;
  const Clock& clock_;
  bool paced_;
  std::size_t next_ = 0;
  std::int64_t start_clock_ = 0;
  std::int64_t start_log_ = 0;
  bool started_ = false;
  PortCounters counters_;
};

// Recording a live port into logs: recording_port.hpp (RecordingPort, CandumpRecorder).

}  // namespace ius::can
