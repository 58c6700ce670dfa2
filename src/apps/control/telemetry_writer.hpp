#pragma once
// ius-control's telemetry (`--telemetry DIR`): DIR/telemetry.csv, one row per N control cycles,
// and DIR/safety_events.csv, one row per safety-monitor event, in the columns of the run
// folder's contract (docs/run-folder.md).
//
// The RT loop fills fixed-size rows and pushes them into preallocated lock-free SPSC rings
// (push*() never allocate, lock, block or throw); a non-RT writer thread formats them and
// writes the files. A full ring drops the row and counts it (never blocks the loop); the counts
// are in stop()'s totals, which ius-control prints at exit. Numbers are written in their
// shortest round-trip form (std::to_chars), so equal runs give byte-identical files; NaN is
// "nan".
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "control/runtime/spsc_ring.hpp"
#include "control/safety/safety_types.hpp"

namespace ius::apps {

// The exact header of telemetry.csv (without the newline).
extern const char* const kTelemetryHeader;
// The exact header of safety_events.csv (without the newline).
extern const char* const kSafetyEventsHeader;

// One telemetry.csv row. Texts are carried as enums and named by the writer thread.
struct TelemetryRow {
  double t_s = 0.0;  // the cycle's time on the loop's clock since ius-control's start
  std::uint64_t cycle = 0;
  std::uint8_t mode = 0;    // runtime::CommandType
  bool restarted = true;    // state: "restarted" while latched, else the safety state
  std::uint8_t safety = 0;  // safety::SafetyState
  bool in_contact = false;
  double force_n = 0.0;            // the normal contact force
  std::array<double, 7> q{};       // measured joint positions, rad
  std::array<double, 7> tau{};     // commanded torques, Nm
  std::array<double, 6> wrench{};  // F/T reading as the I/O delivered it (sensor frame)
  std::array<double, 4> rho{};     // s1, s2, d (m), align_deg; NaN without an active surface
  std::array<double, 4> rho_d{};   // s1_d, s2_d, d_d (m), psi_d (rad); NaN likewise
  std::array<double, 3> tcp_position{};
  std::array<double, 4> tcp_orientation{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
};

// One safety_events.csv row.
struct SafetyEventRow {
  double t_s = 0.0;
  std::int64_t cycle = 0;
  safety::Watch watch = safety::Watch::kReset;
  safety::Reaction action = safety::Reaction::kWarn;
  double value = 0.0;
  double limit = 0.0;
};

struct TelemetryTotals {
  std::uint64_t rows_written = 0;
  std::uint64_t rows_dropped = 0;  // the ring was full
  std::uint64_t events_written = 0;
  std::uint64_t events_dropped = 0;
};

// The text lines, for the writer and for tests (no trailing newline).
std::string formatTelemetryRow(const TelemetryRow& row);
std::string formatSafetyEventRow(const SafetyEventRow& row);

class TelemetryWriter {
 public:
  static constexpr std::size_t kDefaultRowCapacity = 1u << 14;
  static constexpr std::size_t kDefaultEventCapacity = 1u << 10;

  // Creates `dir` if needed, opens (truncates) both files and writes their headers. Throws
  // std::runtime_error naming the path and the OS error. Not RT.
  explicit TelemetryWriter(const std::filesystem::path& dir,
                           std::size_t row_capacity = kDefaultRowCapacity,
                           std::size_t event_capacity = kDefaultEventCapacity);
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  // RT: wait-free, no allocation. False (and counted) when the ring is full.
  bool pushRow(const TelemetryRow& row) noexcept {
    if (rows_.tryPush(row)) return true;
    rows_dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  bool pushEvent(const SafetyEventRow& event) noexcept {
    if (events_.tryPush(event)) return true;
    events_dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  // Not RT: the writer thread (drains every poll_interval_ms).
  void start(int poll_interval_ms = 5);
  // Final drain, closes both files. Idempotent; the totals of the whole run.
  TelemetryTotals stop();
  // Consumer side, without the thread (tests): drains both rings now.
  void drain();

  const std::filesystem::path& telemetryPath() const { return telemetry_path_; }
  const std::filesystem::path& eventsPath() const { return events_path_; }

 private:
  runtime::SpscRing<TelemetryRow> rows_;
  runtime::SpscRing<SafetyEventRow> events_;
  std::atomic<std::uint64_t> rows_dropped_{0};
  std::atomic<std::uint64_t> events_dropped_{0};
  std::uint64_t rows_written_ = 0;  // consumer side
  std::uint64_t events_written_ = 0;
  std::filesystem::path telemetry_path_, events_path_;
  std::FILE* telemetry_ = nullptr;
  std::FILE* events_file_ = nullptr;
  std::thread thread_;
  std::atomic<bool> running_{false};
};

}  // namespace ius::apps
