// Fault injector: the spec parser (good and bad specs) and each fault's effect on real traffic
// over the virtual bus.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <string>

#include "drivers/can/fault_injecting_port.hpp"
#include "drivers/can/frame_timing.hpp"
#include "drivers/can/virtual_bus.hpp"

using namespace ius::can;

namespace {
struct Pair {
  explicit Pair(const char* tag) : name(std::string("fi_") + tag + "_" + std::to_string(getpid())) {
    VirtualBusPort::unlink(name);
    options.rates = BitRates{1000000, 0};
    options.clock = &clock;
    a = std::make_unique<VirtualBusPort>(name, options);
    b = std::make_unique<VirtualBusPort>(name, options);
  }
  ~Pair() { VirtualBusPort::unlink(name); }
  // Lets the bus carry everything queued so far.
  void settle() { clock.advance(5 * kNsPerMs); }
  std::string name;
  ManualClock clock{kNsPerS};
  VirtualBusOptions options;
  std::unique_ptr<VirtualBusPort> a, b;
};

Frame counterFrame(std::uint32_t id, std::uint16_t n) {
  std::uint8_t d[2];
  putU16(d, n);
  return makeFrame(id, d);
}
}  // namespace

TEST_CASE("fault specs parse into rules", "[can][faults]") {
  const auto rules = parseFaultSpec(
      "drop=0.1,seed=3;delay=2ms@0x181; babble=0x001,period=50us,at=1s "
      ";busoff=500ms,for=100ms;silent=2s,dir=tx;corrupt=0.5@0x180-0x1ff");
  REQUIRE(rules.size() == 6);
  CHECK(rules[0].kind == FaultKind::kDrop);
  CHECK(rules[0].probability == 0.1);
  CHECK(rules[0].seed == 3);
  CHECK(rules[1].kind == FaultKind::kDelay);
  CHECK(rules[1].delay_ns == 2000000);
  CHECK(rules[1].id_low == 0x181);
  CHECK(rules[1].id_high == 0x181);
  CHECK(rules[2].kind == FaultKind::kBabble);
  CHECK(rules[2].babble_id == 1);
  CHECK(rules[2].babble_period_ns == 50000);
  CHECK(rules[2].start_ns == 1000000000);
  CHECK(rules[3].kind == FaultKind::kBusOff);
  CHECK(rules[3].start_ns == 500000000);
  CHECK(rules[3].duration_ns == 100000000);
  CHECK(rules[4].direction == FaultDirection::kTx);
  CHECK(rules[5].id_low == 0x180);
  CHECK(rules[5].id_high == 0x1FF);
}

TEST_CASE("bad fault specs are rejected naming the field and value", "[can][faults]") {
  const std::pair<const char*, const char*> bad[] = {
      {"drop=1.5", "drop = '1.5'"},       {"delay=2", "delay = '2'"},
      {"explode=1", "fault = 'explode'"}, {"drop=0.1,colour=red", "option = 'colour'"},
      {"drop=0.1,dir=up", "dir = 'up'"},  {"delay=1ms@0x200-0x100", "@id = '0x200-0x100'"},
      {"babble=0x900", "babble = '900'"}, {"drop", "<fault>=<value>"},
  };
  for (const auto& [spec, expected] : bad) {
    INFO(spec);
    try {
      parseFaultSpec(spec);
      FAIL("accepted a bad spec");
    } catch (const FaultSpecError& e) {
      CHECK(std::string(e.what()).find(expected) != std::string::npos);
    }
  }
}

TEST_CASE("drop=0.1 loses about a tenth of the frames, reproducibly per seed", "[can][faults]") {
  auto run = [](std::uint64_t seed) {
    Pair bus("drop");
    FaultInjectingPort faulty(*bus.a, "drop=0.1,dir=tx,seed=" + std::to_string(seed), bus.clock);
    int received = 0;
    for (int i = 0; i < 4000; ++i) {
      faulty.send(counterFrame(0x181, static_cast<std::uint16_t>(i)));
      bus.clock.advance(200 * kNsPerUs);
      Frame f;
      while (bus.b->receive(f)) ++received;
    }
    CHECK(faulty.faults().dropped == static_cast<std::uint64_t>(4000 - received));
    return received;
  };
  const int first = run(3);
  // Binomial(4000, 0.1): mean 400 lost, sigma 19; 5 sigma either way.
  CHECK(4000 - first > 400 - 95);
  CHECK(4000 - first < 400 + 95);
  CHECK(run(3) == first);
  CHECK(run(4) != first);
}

TEST_CASE("delay applies only to the selected id and by the given time", "[can][faults]") {
  Pair bus("delay");
  FaultInjectingPort faulty(*bus.a, "delay=2ms@0x181", bus.clock);
  const std::int64_t t0 = bus.clock.nowNs();
  faulty.send(counterFrame(0x181, 1));
  faulty.send(counterFrame(0x281, 2));
  bus.clock.advance(kNsPerMs);
  Frame pump_frame;
  faulty.receive(pump_frame);  // a receive on the faulty side pumps its queue
  Frame f;
  REQUIRE(bus.b->receive(f));
  CHECK(f.id() == 0x281);  // undelayed
  CHECK_FALSE(bus.b->receive(f));
  bus.clock.set(t0 + 2 * kNsPerMs);
  Frame dummy;
  faulty.receive(dummy);
  bus.clock.advance(200 * kNsPerUs);
  REQUIRE(bus.b->receive(f));
  CHECK(f.id() == 0x181);
  CHECK(f.timestamp_ns >= t0 + 2 * kNsPerMs);
  CHECK(faulty.faults().delayed == 1);
}

TEST_CASE("duplicate, corrupt and reorder change the stream as specified", "[can][faults]") {
  Pair bus("mangle");
  SECTION("duplicate=1 sends every frame twice") {
    FaultInjectingPort faulty(*bus.a, "duplicate=1", bus.clock);
    faulty.send(counterFrame(0x100, 7));
    bus.settle();
    Frame f;
    int n = 0;
    while (bus.b->receive(f)) {
      CHECK(getU16(f.data()) == 7);
      ++n;
    }
    CHECK(n == 2);
  }
  SECTION("corrupt=1 flips exactly one data bit") {
    FaultInjectingPort faulty(*bus.a, "corrupt=1,seed=9", bus.clock);
    for (std::uint16_t v = 0; v < 50; ++v) {
      faulty.send(counterFrame(0x100, static_cast<std::uint16_t>(v * 977)));
      bus.settle();
      Frame f;
      REQUIRE(bus.b->receive(f));
      CHECK(__builtin_popcount(getU16(f.data()) ^ static_cast<std::uint16_t>(v * 977)) == 1);
    }
  }
  SECTION("reorder=1 on receive swaps neighbours") {
    FaultInjectingPort faulty(*bus.b, "reorder=1,dir=rx", bus.clock);
    std::vector<int> order;
    for (std::uint16_t v = 0; v < 6; ++v) {
      bus.a->send(counterFrame(0x100, v));
      bus.clock.advance(200 * kNsPerUs);
      Frame f;
      while (faulty.receive(f)) order.push_back(getU16(f.data()));
    }
    CHECK(order == std::vector<int>{1, 0, 3, 2, 5, 4});
  }
}

TEST_CASE("a babbling node with a low id starves the others", "[can][faults]") {
  Pair bus("babble");
  VirtualBusPort victim(bus.name, bus.options);
  FaultInjectingPort babbler(*bus.a, "babble=0x001,period=100us,len=8", bus.clock);
  // The victim wants to send one 0x181 frame per ms; 8-byte frames every 100 us at id 1 keep the
  // 1 Mbit/s bus busy (each takes >= 111 us), so the victim never wins arbitration.
  int delivered = 0, babble_seen = 0;
  Frame start;
  babbler.receive(start);  // the babbler is already on the bus
  for (int ms = 0; ms < 20; ++ms) {
    victim.send(counterFrame(0x181, static_cast<std::uint16_t>(ms)));
    for (int step = 0; step < 10; ++step) {
      bus.clock.advance(100 * kNsPerUs);
      Frame dummy;
      babbler.receive(dummy);
      Frame f;
      while (bus.b->receive(f)) (f.id() == 0x181 ? delivered : babble_seen)++;
    }
  }
  CHECK(babble_seen > 100);
  CHECK(delivered == 0);
  CHECK(babbler.faults().babbled >= 150);
}

TEST_CASE("bus-off refuses sends for its window, silent swallows both ways", "[can][faults]") {
  Pair bus("off");
  FaultInjectingPort faulty(*bus.a, "busoff=1ms,for=2ms;silent=10ms", bus.clock);
  CHECK(faulty.send(counterFrame(0x100, 1)) == SendStatus::kOk);
  CHECK(faulty.state() == BusState::kErrorActive);
  bus.clock.advance(1500 * kNsPerUs);
  CHECK(faulty.state() == BusState::kBusOff);
  CHECK(faulty.send(counterFrame(0x100, 2)) == SendStatus::kBusOff);
  bus.clock.advance(2 * kNsPerMs);
  CHECK(faulty.state() == BusState::kErrorActive);
  CHECK(faulty.send(counterFrame(0x100, 3)) == SendStatus::kOk);
  Frame f;
  std::vector<int> got;
  bus.settle();
  while (bus.b->receive(f)) got.push_back(getU16(f.data()));
  CHECK(got == std::vector<int>{1, 3});
  bus.clock.advance(10 * kNsPerMs);
  CHECK(faulty.send(counterFrame(0x100, 4)) == SendStatus::kOk);
  bus.b->send(counterFrame(0x200, 5));
  bus.settle();
  CHECK_FALSE(bus.b->receive(f));
  CHECK_FALSE(faulty.receive(f));
  CHECK(faulty.faults().silenced == 2);
  CHECK(faulty.faults().refused_bus_off == 1);
}
