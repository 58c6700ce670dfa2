// Bus schedule: figures against a hand calculation, the sim board within 70%, and refusal of an
// overloaded layout with the figures in the message.
#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "drivers/canopen/bus_schedule.hpp"

using namespace ius;

namespace {
board::Board boardWith(std::vector<board::Bus> buses, int drives_on_first, bool ft) {
  board::Board b;
  b.name = "test";
  b.control.rate_hz = 1000;
  b.buses = std::move(buses);
  for (int i = 0; i < drives_on_first; ++i) {
    board::Drive d;
    d.joint = "j" + std::to_string(i + 1);
    d.bus = b.buses[0].name;
    d.node_id = i + 1;
    b.drives.push_back(d);
  }
  if (ft) {
    board::ForceTorqueSensor s;
    s.bus = b.buses.back().name;
    s.rate_hz = 1000;
    b.ft = s;
  }
  return b;
}
}  // namespace

TEST_CASE("seven classical CST drives on one bus: hand-calculated figures and refusal",
          "[canopen][schedule]") {
  board::Bus bus;
  bus.name = "can0";
  const auto b = boardWith({bus}, 7, false);
  const auto s = canopen::computeBusSchedule(b);
  REQUIRE(s.buses.size() == 1);
  const auto& t = s.buses[0];
  // Per cycle at 1 Mbit/s (1 bit = 1 us): SYNC 0 bytes 55; each drive RPDO1 4 bytes 95, TPDO1
  // 8 bytes 135, TPDO2 4 bytes 95; heartbeats 1 byte 65 bits every 10 ms = 6.5 per drive.
  CHECK(t.sync_us == Approx(55));
  CHECK(t.drive_pdo_us == Approx(7 * (95 + 135 + 95)));
  CHECK(t.heartbeat_us == Approx(7 * 6.5));
  CHECK(t.nominal_bits == Approx(55 + 7 * 325 + 45.5));
  CHECK(t.load_pct == Approx(100.0 * (55 + 7 * 325 + 45.5) / 1000.0));
  CHECK(s.max_load_pct == Approx(t.load_pct));
  try {
    canopen::requireFeasibleSchedule(s);
    FAIL("an overloaded bus was accepted");
  } catch (const canopen::BusOverloadError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("can0") != std::string::npos);
    CHECK(what.find("237.6%") != std::string::npos);
    CHECK(what.find("2376 nominal bit times") != std::string::npos);
    CHECK(what.find("7 drive(s)") != std::string::npos);
  }
}

TEST_CASE("CAN FD bus figures and the F/T sensor's share", "[canopen][schedule]") {
  board::Bus fd;
  fd.name = "fd0";
  fd.fd = true;
  fd.data_bitrate = 5000000;
  board::Bus ft;
  ft.name = "ft";
  const auto b = boardWith({fd, ft}, 4, true);
  const auto s = canopen::computeBusSchedule(b);
  const auto& a = s.buses[0];
  // RPDO1 FD 4 bytes: 34 nominal + (37 + 9 + 4 + 17 + 6 = 73) data bits at 5 Mbit/s = 48.6 us;
  // TPDO1 FD 12 bytes: 34 + 153 / 5 = 64.6 us.
  CHECK(a.drive_pdo_us == Approx(4 * (48.6 + 64.6)));
  CHECK(a.sync_us == Approx(55));
  // F/T: request 1 byte 65 us + two 8-byte replies 135 us each.
  CHECK(s.buses[1].ft_us == Approx(65 + 2 * 135));
  CHECK(s.buses[1].load_pct == Approx(33.5));
  CHECK_NOTHROW(canopen::requireFeasibleSchedule(s));
  // Half the F/T rate halves its share.
  auto slow = b;
  slow.ft->rate_hz = 500;
  CHECK(canopen::computeBusSchedule(slow).buses[1].ft_us == Approx((65 + 2 * 135) / 2.0));
}

TEST_CASE("the sim board's layout is feasible", "[canopen][schedule]") {
  const auto b = board::loadBoard(IUS_BOARDS_DIR "/sim");
  const auto s = canopen::computeBusSchedule(b);
  for (const auto& t : s.buses) INFO(t.describe());
  CHECK(s.max_load_pct <= 70.0);
  CHECK(s.max_load_pct > 10.0);
  CHECK_NOTHROW(canopen::requireFeasibleSchedule(s));
}

TEST_CASE("a drive on an unknown bus is an error naming it", "[canopen][schedule]") {
  board::Bus bus;
  bus.name = "can0";
  auto b = boardWith({bus}, 1, false);
  b.drives[0].bus = "can9";
  CHECK_THROWS_WITH(canopen::computeBusSchedule(b), Catch::Contains("can9"));
}
