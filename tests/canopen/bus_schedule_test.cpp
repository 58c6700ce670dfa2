// Bus schedule: figures against a hand calculation, the sim and rtbox boards within 70% with
// classic CiA 301 PDOs, refusal of an overloaded layout with the figures in the message and of
// a drive on a CAN FD bus.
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

TEST_CASE("one classic drive per bus and the F/T sensor's share", "[canopen][schedule]") {
  board::Bus arm, ft;
  arm.name = "arm";
  ft.name = "ft";
  const auto b = boardWith({arm, ft}, 1, true);
  const auto s = canopen::computeBusSchedule(b);
  const auto& a = s.buses[0];
  // SYNC 55 + RPDO1 95 + TPDO1 135 + TPDO2 95 + heartbeat 6.5 = 386.5 us of 1000.
  CHECK(a.drive_pdo_us == Approx(95 + 135 + 95));
  CHECK(a.load_pct == Approx(38.65));
  // F/T: request 1 byte 65 us + two 8-byte replies 135 us each.
  CHECK(s.buses[1].ft_us == Approx(65 + 2 * 135));
  CHECK(s.buses[1].load_pct == Approx(33.5));
  CHECK_NOTHROW(canopen::requireFeasibleSchedule(s));
  // Half the F/T rate halves its share.
  auto slow = b;
  slow.ft->rate_hz = 500;
  CHECK(canopen::computeBusSchedule(slow).buses[1].ft_us == Approx((65 + 2 * 135) / 2.0));
  // Two drives on one bus at 1 kHz: 55 + 2 x 325 + 13 = 718 us, over 70%.
  const auto two = canopen::computeBusSchedule(boardWith({arm}, 2, false));
  CHECK(two.buses[0].load_pct == Approx(71.8));
  CHECK_THROWS_AS(canopen::requireFeasibleSchedule(two), canopen::BusOverloadError);
  // At 500 Hz (drive-side interpolation) three fit: (55 + 3 x 325 + 3 x 13) / 2000.
  auto half = boardWith({arm}, 3, false);
  half.control.rate_hz = 500;
  CHECK(canopen::computeBusSchedule(half).buses[0].load_pct == Approx(53.45));
}

TEST_CASE("a drive on a CAN FD bus is refused: the drives speak classic CiA 301",
          "[canopen][schedule][issue16]") {
  board::Bus fd;
  fd.name = "fd0";
  fd.fd = true;
  fd.data_bitrate = 5000000;
  CHECK_THROWS_WITH(canopen::computeBusSchedule(boardWith({fd}, 1, false)),
                    Catch::Contains("bus 'fd0': fd = true") && Catch::Contains("joint 'j1'") &&
                        Catch::Contains("classic CiA 301"));
  // The F/T sensor alone on an FD-capable bus is fine (its frames are classical).
  board::Bus arm;
  arm.name = "arm";
  auto b = boardWith({arm, fd}, 1, true);
  CHECK(canopen::computeBusSchedule(b).buses[1].ft_us == Approx(65 + 2 * 135));
}

TEST_CASE("the rtbox board's schedule: at or under 70% on every bus at 1 kHz",
          "[canopen][schedule][issue16]") {
  const auto b = board::loadBoard(IUS_BOARDS_DIR "/rtbox");
  const auto s = canopen::computeBusSchedule(b);
  REQUIRE(b.control.rate_hz == 1000);
  int drive_buses = 0;
  for (const auto& t : s.buses) {
    INFO(t.describe());
    CHECK(t.load_pct <= 70.0);
    CHECK_FALSE(t.fd);
    if (t.drives > 0) {
      ++drive_buses;
      CHECK(t.load_pct == Approx(38.65));
    }
  }
  CHECK(drive_buses == 7);
  CHECK_NOTHROW(canopen::requireFeasibleSchedule(s));
}

TEST_CASE("a drive on an unknown bus is an error naming it", "[canopen][schedule]") {
  board::Bus bus;
  bus.name = "can0";
  auto b = boardWith({bus}, 1, false);
  b.drives[0].bus = "can9";
  CHECK_THROWS_WITH(canopen::computeBusSchedule(b), Catch::Contains("can9"));
}
