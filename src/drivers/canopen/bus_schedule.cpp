#include "drivers/canopen/bus_schedule.hpp"

#include <cstdio>

#include "drivers/canopen/pdo_layout.hpp"
#include "drivers/ft/ati_netft_protocol.hpp"

namespace ius::canopen {

namespace {
double wireUs(std::uint8_t len, bool fd_frame, const can::BitRates& rates) {
  return can::worstCaseFrameBits(len, false, fd_frame, fd_frame).durationUs(rates);
}
}  // namespace

std::string BusTraffic::describe() const {
  char text[512];
  std::snprintf(
      text, sizeof text,
      "bus '%s' (%u bit/s%s%s): %.1f us per %.1f us cycle = %.1f%% (%.0f nominal bit times: "
      "SYNC %.1f us, %d drive(s) PDOs %.1f us%s, F/T %.1f us, heartbeats %.1f us)",
      bus.c_str(), rates.nominal, fd ? ", CAN FD data " : "",
      fd ? std::to_string(rates.data).c_str() : "", busy_us, cycle_us, load_pct, nominal_bits,
      sync_us, drives, drive_pdo_us,
      drives > 0 ? " [classic CiA 301 per drive: RPDO1 4 B, TPDO1 8 B, TPDO2 4 B]" : "", ft_us,
      heartbeat_us);
  return text;
}

BusSchedule computeBusSchedule(const board::Board& board, const ScheduleOptions& options) {
  BusSchedule schedule;
  const double rate = board.control.rate_hz;
  const double cycle_us = 1e6 / rate;
  for (const auto& bus : board.buses) {
    BusTraffic t;
    t.bus = bus.name;
    t.fd = bus.fd;
    t.rates = can::BitRates{bus.bitrate, bus.fd ? bus.data_bitrate : 0};
    t.cycle_us = cycle_us;
    schedule.buses.push_back(t);
  }
  auto find = [&](const std::string& name, const char* who) -> BusTraffic& {
    for (auto& t : schedule.buses) {
      if (t.bus == name) return t;
    }
    throw std::invalid_argument(std::string(who) + " names bus '" + name +
                                "', which the board does not define");
  };
  for (const auto& drive : board.drives) {
    BusTraffic& t = find(drive.bus, ("drive for joint '" + drive.joint + "'").c_str());
    if (t.fd) {
      throw std::invalid_argument(
          "bus '" + t.bus + "': fd = true but the drive for joint '" + drive.joint +
          "' is on it: the drives speak classic CiA 301 (PDOs of at most 8 bytes, no CANopen "
          "FD); set fd: false");
    }
    ++t.drives;
    t.drive_pdo_us += wireUs(kRpdo1Bytes, false, t.rates) + wireUs(kTpdo1Bytes, false, t.rates) +
                      wireUs(kTpdo2Bytes, false, t.rates);
    // One heartbeat (1 byte, classical) per producer period.
    t.heartbeat_us +=
        wireUs(1, false, t.rates) * (cycle_us / (options.heartbeat_period_ms * 1000.0));
  }
  if (board.ft) {
    BusTraffic& t = find(board.ft->bus, "the F/T sensor");
    t.has_ft = true;
    const double per_cycle = board.ft->rate_hz / rate;  // requests per control cycle
    t.ft_us = per_cycle * (wireUs(ft::kRequestBytes, false, t.rates) +
                           ft::kRepliesPerRequest * wireUs(ft::kReplyBytes, false, t.rates));
  }
  for (auto& t : schedule.buses) {
    if (t.drives > 0) t.sync_us = wireUs(0, false, t.rates);
    t.busy_us = t.sync_us + t.drive_pdo_us + t.ft_us + t.heartbeat_us;
    t.nominal_bits = t.busy_us * t.rates.nominal / 1e6;
    t.load_pct = 100.0 * t.busy_us / t.cycle_us;
    if (t.load_pct > schedule.max_load_pct || schedule.busiest.empty()) {
      schedule.max_load_pct = t.load_pct;
      schedule.busiest = t.bus;
    }
  }
  return schedule;
}

void requireFeasibleSchedule(const BusSchedule& schedule, double limit) {
  std::string message;
  for (const auto& t : schedule.buses) {
    if (t.load_pct > limit) {
      char head[64];
      std::snprintf(head, sizeof head, "load above %.0f%%: ", limit);
      message += (message.empty() ? "" : "; ") + std::string(head) + t.describe();
    }
  }
  if (!message.empty()) {
    throw BusOverloadError(
        "CAN bus schedule refused: " + message +
        ". Spread the drives over more buses or lower control.rate_hz (with drive-side "
        "interpolation)");
  }
}

}  // namespace ius::canopen
