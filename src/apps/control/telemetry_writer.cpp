#include "apps/control/telemetry_writer.hpp"

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "control/runtime/command.hpp"

namespace ius::apps {

const char* const kTelemetryHeader =
    "t_s,cycle,mode,state,safety,in_contact,force_n,"
    "q1,q2,q3,q4,q5,q6,q7,tau1,tau2,tau3,tau4,tau5,tau6,tau7,fx,fy,fz,tx,ty,tz,"
    "s1,s2,d,align_deg,s1_d,s2_d,d_d,psi_d,tcp_x,tcp_y,tcp_z,tcp_qw,tcp_qx,tcp_qy,tcp_qz";
const char* const kSafetyEventsHeader = "t_s,cycle,watch,value,limit,action";

namespace {

// Appends ",<value>" in the shortest form that reads back to the same double.
void appendNumber(std::string& line, double value, bool comma = true) {
  if (comma) line.push_back(',');
  if (std::isnan(value)) {
    line += "nan";
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  line.append(buffer, result.ptr);
}

void appendInteger(std::string& line, long long value) {
  line.push_back(',');
  line += std::to_string(value);
}

template <std::size_t N>
void appendAll(std::string& line, const std::array<double, N>& values) {
  for (const double v : values) appendNumber(line, v);
}

std::FILE* openTruncated(const std::filesystem::path& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) {
    throw std::runtime_error("telemetry file '" + path.string() +
                             "' cannot be opened: " + std::strerror(errno));
  }
  return file;
}

}  // namespace

std::string formatTelemetryRow(const TelemetryRow& row) {
  std::string line;
  line.reserve(640);
  appendNumber(line, row.t_s, false);
  appendInteger(line, static_cast<long long>(row.cycle));
  line.push_back(',');
  line += runtime::toString(static_cast<runtime::CommandType>(row.mode));
  const auto safety_state = static_cast<safety::SafetyState>(row.safety);
  line.push_back(',');
  line += row.restarted ? "restarted" : safety::toString(safety_state);
  line.push_back(',');
  line += safety::toString(safety_state);
  appendInteger(line, row.in_contact ? 1 : 0);
  appendNumber(line, row.force_n);
  appendAll(line, row.q);
  appendAll(line, row.tau);
  appendAll(line, row.wrench);
  appendAll(line, row.rho);
  appendAll(line, row.rho_d);
  appendAll(line, row.tcp_position);
  appendAll(line, row.tcp_orientation);
  return line;
}

std::string formatSafetyEventRow(const SafetyEventRow& row) {
  std::string line;
  appendNumber(line, row.t_s, false);
  appendInteger(line, static_cast<long long>(row.cycle));
  line.push_back(',');
  line += safety::toString(row.watch);
  appendNumber(line, row.value);
  appendNumber(line, row.limit);
  line.push_back(',');
  line += safety::toString(row.action);
  return line;
}

TelemetryWriter::TelemetryWriter(const std::filesystem::path& dir, std::size_t row_capacity,
                                 std::size_t event_capacity)
    : rows_(row_capacity),
      events_(event_capacity),
      telemetry_path_(dir / "telemetry.csv"),
      events_path_(dir / "safety_events.csv") {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    throw std::runtime_error("telemetry directory '" + dir.string() +
                             "' cannot be created: " + error.message());
  }
  telemetry_ = openTruncated(telemetry_path_);
  try {
    events_file_ = openTruncated(events_path_);
  } catch (...) {
    std::fclose(telemetry_);
    throw;
  }
  std::fprintf(telemetry_, "%s\n", kTelemetryHeader);
  std::fprintf(events_file_, "%s\n", kSafetyEventsHeader);
}

TelemetryWriter::~TelemetryWriter() {
  stop();
}

void TelemetryWriter::start(int poll_interval_ms) {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this, poll_interval_ms] {
    while (running_.load(std::memory_order_relaxed)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(poll_interval_ms));
    }
  });
}

void TelemetryWriter::drain() {
  if (telemetry_ == nullptr) return;
  TelemetryRow row;
  std::string line;
  while (rows_.tryPop(row)) {
    line = formatTelemetryRow(row);
    line.push_back('\n');
    std::fwrite(line.data(), 1, line.size(), telemetry_);
    ++rows_written_;
  }
  SafetyEventRow event;
  while (events_.tryPop(event)) {
    line = formatSafetyEventRow(event);
    line.push_back('\n');
    std::fwrite(line.data(), 1, line.size(), events_file_);
    ++events_written_;
  }
}

TelemetryTotals TelemetryWriter::stop() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
  drain();
  if (telemetry_ != nullptr) {
    std::fclose(telemetry_);
    telemetry_ = nullptr;
  }
  if (events_file_ != nullptr) {
    std::fclose(events_file_);
    events_file_ = nullptr;
  }
  TelemetryTotals totals;
  totals.rows_written = rows_written_;
  totals.rows_dropped = rows_dropped_.load();
  totals.events_written = events_written_;
  totals.events_dropped = events_dropped_.load();
  return totals;
}

}  // namespace ius::apps
