#pragma once
// The worst-case traffic each bus must carry per control cycle, from the board: the SYNC, each
// drive's classic CiA 301 RPDO1, TPDO1 and TPDO2 (pdo_layout.hpp), the F/T request and its two
// replies (scaled by the F/T rate over the control rate), and the heartbeats (scaled by their
// period). Every frame is counted at its worst-case stuffed length (frame_timing.hpp).
// A drive on a bus with fd: true is refused (std::invalid_argument naming the bus and the
// joint): there is no CANopen FD layout. Start-up refuses a board whose busiest bus exceeds the
// limit (70%), with the figures.
#include <stdexcept>
#include <string>
#include <vector>

#include "board/board.hpp"
#include "drivers/can/frame_timing.hpp"

namespace ius::canopen {

struct BusTraffic {
  std::string bus;
  can::BitRates rates;
  bool fd = false;
  int drives = 0;
  bool has_ft = false;
  double cycle_us = 0.0;
  // Wire time per control cycle, by source (us).
  double sync_us = 0.0;
  double drive_pdo_us = 0.0;  // all drives, RPDO + TPDOs
  double ft_us = 0.0;
  double heartbeat_us = 0.0;
  double busy_us = 0.0;       // the sum
  double nominal_bits = 0.0;  // busy time in nominal bit times (what "bits per cycle" means on FD)
  double load_pct = 0.0;
  std::string describe() const;  // one line with every figure
};

struct BusSchedule {
  std::vector<BusTraffic> buses;
  double max_load_pct = 0.0;
  std::string busiest;
};

struct ScheduleOptions {
  double heartbeat_period_ms = 10.0;  // the producer time the master configures
  double load_limit_pct = 70.0;
};

class BusOverloadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws std::invalid_argument when a drive or the F/T sensor names a bus the board lacks.
BusSchedule computeBusSchedule(const board::Board& board, const ScheduleOptions& options = {});
// Throws BusOverloadError listing every bus over the limit with its figures.
void requireFeasibleSchedule(const BusSchedule& schedule, double load_limit_pct = 70.0);

}  // namespace ius::canopen
