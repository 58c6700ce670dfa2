#pragma once
// Host-side driver for an ATI Net F/T on CAN. Each cycle: processInputs() (or onFrame() when the
// bus is shared and someone else drains it), then requestSample(). Counts are converted with the
// board's counts-per-force / counts-per-torque; a software tare and the sensor's own bias
// (opcode 0x04) are both available. A reading is saturated when a channel is at the int16 limit,
// beyond the board's range, or the status says so; it is stale when no new sample (with a new
// sample counter) has arrived within stale_after_ns. RT-safe after construction.
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "drivers/can/can_port.hpp"

namespace ius::ft {

using Wrench = Eigen::Matrix<double, 6, 1>;  // Fx Fy Fz (N), Tx Ty Tz (Nm), sensor frame

struct FtDriverConfig {
  std::uint32_t base_id = 0;
  double counts_per_force = 1.0;   // counts per N
  double counts_per_torque = 1.0;  // counts per Nm
  double force_range_n = 0.0;      // 0: no range check
  double torque_range_nm = 0.0;
  std::int64_t stale_after_ns = 5'000'000;
};

struct FtReading {
  Wrench wrench = Wrench::Zero();  // tared
  Wrench untared = Wrench::Zero();
  std::array<std::int16_t, 6> counts{};  // Fx Fy Fz Tx Ty Tz as received
  std::uint16_t status = 0;
  std::uint16_t sample_counter = 0;
  std::int64_t stamp_ns = 0;  // receive time of the newest sample (a repeated counter keeps it)
  bool valid = false;         // at least one complete sample so far
  bool saturated = false;
  bool stale = true;
};

struct FtStatistics {
  std::uint64_t requests = 0;
  std::uint64_t samples = 0;
  std::uint64_t incomplete = 0;    // a base+6 without its base+5 (or the reverse)
  std::uint64_t counter_gaps = 0;  // samples the counter says we missed
  std::uint64_t repeated = 0;      // a sample whose counter did not move
  std::uint64_t saturations = 0;
  std::uint64_t send_failures = 0;
};

class AtiNetFtCanDriver {
 public:
  // Throws std::invalid_argument for counts <= 0 or a base id that leaves no room for +6.
  AtiNetFtCanDriver(can::Port& port, const FtDriverConfig& config);

  void requestSample(std::int64_t now_ns);
  void requestDeviceBias();
  void processInputs(std::int64_t now_ns);                     // drains the port
  bool onFrame(const can::Frame& frame, std::int64_t now_ns);  // true when it was ours
  // Software tare: the current (untared) wrench becomes zero.
  void tare();
  void clearTare() { tare_.setZero(); }
  // A tare taken earlier (stored with its age by the caller) becomes the offset.
  void setTareOffset(const Wrench& offset) { tare_ = offset; }
  // Recomputes staleness for `now` (processInputs does this too).
  void updateStale(std::int64_t now_ns);

  const FtReading& reading() const { return reading_; }
  const FtStatistics& statistics() const { return stats_; }
  const Wrench& tareOffset() const { return tare_; }

 private:
  can::Port& port_;
  FtDriverConfig config_;
  FtReading reading_;
  FtStatistics stats_;
  Wrench tare_ = Wrench::Zero();
  std::array<std::int16_t, 4> first_half_{};  // Fx Tx Fy Ty
  bool have_first_half_ = false;
  std::int64_t last_new_sample_ns_ = 0;
};

}  // namespace ius::ft
