// ATI Net F/T CAN driver against the F/T emulator over the virtual bus: counts conversion,
// software tare and device bias, saturation, stale data and protocol irregularities.
#include <catch2/catch.hpp>

#include <unistd.h>

#include "drivers/can/virtual_bus.hpp"
#include "drivers/emulators/ati_ft_emulator.hpp"
#include "drivers/ft/ati_netft_can.hpp"
#include "drivers/ft/ati_netft_protocol.hpp"
#include "support/alloc_counter.hpp"

using namespace ius;

namespace {
struct FtRig {
  FtRig() : name("ft_" + std::to_string(getpid()) + "_" + std::to_string(counter++)) {
    can::VirtualBusPort::unlink(name);
    options.clock = &clock;
    host_port = std::make_unique<can::VirtualBusPort>(name, options);
    sensor_port = std::make_unique<can::VirtualBusPort>(name, options);
    config.base_id = 0x020;
    config.counts_per_force = 200;  // boards/sim: Mini45
    config.counts_per_torque = 4000;
    config.force_range_n = 145;
    config.torque_range_nm = 5;
    config.stale_after_ns = 5 * can::kNsPerMs;
    driver = std::make_unique<ft::AtiNetFtCanDriver>(*host_port, config);
    emulator = std::make_unique<emulators::AtiFtEmulator>(
        *sensor_port, emulators::FtEmulatorConfig{0x020, 200, 4000});
  }
  ~FtRig() { can::VirtualBusPort::unlink(name); }
  // One 1 ms cycle: read what arrived, request the next sample, let the bus run.
  void cycle() {
    driver->processInputs(clock.nowNs());
    driver->requestSample(clock.nowNs());
    for (int i = 0; i < 20; ++i) {
      clock.advance(50 * can::kNsPerUs);
      emulator->poll(clock.nowNs());
    }
  }
  static inline int counter = 0;
  std::string name;
  can::ManualClock clock{can::kNsPerS};
  can::VirtualBusOptions options;
  std::unique_ptr<can::VirtualBusPort> host_port, sensor_port;
  ft::FtDriverConfig config;
  std::unique_ptr<ft::AtiNetFtCanDriver> driver;
  std::unique_ptr<emulators::AtiFtEmulator> emulator;
};
}  // namespace

TEST_CASE("F/T counts convert to newtons and newton-metres per channel", "[ft]") {
  FtRig rig;
  rig.emulator->setLoad({1.5, -2.25, 10.0, 0.125, -0.5, 0.01});
  rig.cycle();
  rig.cycle();
  const ft::FtReading& r = rig.driver->reading();
  REQUIRE(r.valid);
  CHECK_FALSE(r.stale);
  CHECK_FALSE(r.saturated);
  // Counts: 300, -450, 2000 (x200) and 500, -2000, 40 (x4000).
  CHECK(r.counts == std::array<std::int16_t, 6>{300, -450, 2000, 500, -2000, 40});
  CHECK(r.wrench[0] == Approx(1.5));
  CHECK(r.wrench[1] == Approx(-2.25));
  CHECK(r.wrench[2] == Approx(10.0));
  CHECK(r.wrench[3] == Approx(0.125));
  CHECK(r.wrench[4] == Approx(-0.5));
  CHECK(r.wrench[5] == Approx(0.01));
  CHECK(rig.driver->statistics().samples == 1);
  CHECK(rig.driver->statistics().incomplete == 0);
}

TEST_CASE("software tare and the sensor's bias both zero the current load", "[ft]") {
  FtRig rig;
  rig.emulator->setLoad({2.0, 0.0, -4.0, 0.0, 0.1, 0.0});
  rig.cycle();
  rig.cycle();
  rig.driver->tare();
  CHECK(rig.driver->reading().wrench.norm() == Approx(0.0).margin(1e-12));
  rig.emulator->setLoad({2.5, 0.0, -4.0, 0.0, 0.1, 0.0});
  rig.cycle();
  rig.cycle();
  CHECK(rig.driver->reading().wrench[0] == Approx(0.5));
  CHECK(rig.driver->reading().untared[0] == Approx(2.5));
  rig.driver->clearTare();
  rig.driver->requestDeviceBias();
  rig.cycle();
  rig.cycle();
  rig.cycle();
  CHECK(rig.driver->reading().counts == std::array<std::int16_t, 6>{0, 0, 0, 0, 0, 0});
  rig.emulator->setLoad({2.5, 1.0, -4.0, 0.0, 0.1, 0.0});
  rig.cycle();
  rig.cycle();
  CHECK(rig.driver->reading().wrench[1] == Approx(1.0));
  CHECK(rig.driver->reading().wrench[0] == Approx(0.0).margin(1e-12));
}

TEST_CASE("a load beyond the board's range or the int16 limit is flagged saturated", "[ft]") {
  FtRig rig;
  rig.emulator->setLoad({150.0, 0, 0, 0, 0, 0});  // > 145 N range, 30000 counts
  rig.cycle();
  rig.cycle();
  CHECK(rig.driver->reading().saturated);
  CHECK(rig.driver->reading().status == 0);
  rig.emulator->setLoad({0, 0, 0, 0, 9.0, 0});  // 36000 counts: clipped by the sensor
  rig.cycle();
  rig.cycle();
  CHECK(rig.driver->reading().saturated);
  CHECK(rig.driver->reading().counts[4] == INT16_MAX);
  CHECK((rig.driver->reading().status & ft::kStatusSaturated) != 0);
  rig.emulator->setLoad({1, 0, 0, 0, 0, 0});
  rig.cycle();
  rig.cycle();
  CHECK_FALSE(rig.driver->reading().saturated);
  CHECK(rig.driver->statistics().saturations == 4);  // two saturated samples per load
}

TEST_CASE("a silent or stuck sensor makes the reading stale after the limit", "[ft]") {
  FtRig rig;
  rig.emulator->setLoad({1, 0, 0, 0, 0, 0});
  for (int i = 0; i < 5; ++i) rig.cycle();
  CHECK_FALSE(rig.driver->reading().stale);
  rig.emulator->setSilent(true);
  int cycles_until_stale = 0;
  while (!rig.driver->reading().stale && cycles_until_stale < 50) {
    rig.cycle();
    ++cycles_until_stale;
  }
  // Stale once more than 5 ms passed without a sample.
  CHECK(cycles_until_stale >= 5);
  CHECK(cycles_until_stale <= 7);
  rig.emulator->setSilent(false);
  rig.cycle();
  rig.cycle();
  CHECK_FALSE(rig.driver->reading().stale);
  // A sensor that answers with the same counter is not giving new data.
  rig.emulator->setFrozenCounter(true);
  for (int i = 0; i < 10; ++i) rig.cycle();
  CHECK(rig.driver->reading().stale);
  CHECK(rig.driver->statistics().repeated >= 8);
  CHECK(rig.driver->statistics().counter_gaps >= 4);  // the silent samples were counted as missed
}

TEST_CASE("a status frame without its force frame is counted, not decoded", "[ft]") {
  FtRig rig;
  can::VirtualBusPort rogue(rig.name, rig.options);
  std::uint8_t d[8] = {1, 0, 2, 0, 0, 0, 9, 0};
  rogue.send(can::makeFrame(0x026, d));
  rig.clock.advance(can::kNsPerMs);
  rig.driver->processInputs(rig.clock.nowNs());
  CHECK(rig.driver->statistics().incomplete == 1);
  CHECK_FALSE(rig.driver->reading().valid);
  CHECK(rig.driver->reading().stale);
}

TEST_CASE("the F/T driver's cycle does not allocate", "[ft][rt]") {
  FtRig rig;
  rig.emulator->setLoad({1, 2, 3, 0.1, 0.2, 0.3});
  rig.cycle();
  const std::size_t n = testing::countAllocations([&] {
    for (int i = 0; i < 100; ++i) rig.cycle();
  });
  CHECK(n == 0);
  CHECK(rig.driver->reading().wrench[2] == Approx(3.0));
}

TEST_CASE("bad F/T configuration is rejected naming the value", "[ft]") {
  can::ManualClock clock;
  const std::string name = "ft_bad_" + std::to_string(getpid());
  can::VirtualBusOptions options;
  options.clock = &clock;
  can::VirtualBusPort port(name, options);
  ft::FtDriverConfig c;
  c.counts_per_force = 0;
  CHECK_THROWS_WITH(ft::AtiNetFtCanDriver(port, c), Catch::Contains("counts_per_force = 0"));
  c.counts_per_force = 1;
  c.base_id = 0x7FC;
  CHECK_THROWS_WITH(ft::AtiNetFtCanDriver(port, c), Catch::Contains("base_id = 2044"));
  can::VirtualBusPort::unlink(name);
}
