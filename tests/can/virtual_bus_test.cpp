// The shared-memory virtual bus: broadcast, arbitration by id, timing model, bus load, several
// processes, configuration mismatches and overflow accounting.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "drivers/can/frame_timing.hpp"
#include "drivers/can/shared_clock.hpp"
#include "drivers/can/virtual_bus.hpp"

using namespace ius::can;

namespace {
std::string uniqueBus(const char* tag) {
  return std::string("test_") + tag + "_" + std::to_string(getpid());
}

struct BusFixture {
  explicit BusFixture(const char* tag, bool fd = false) : name(uniqueBus(tag)) {
    VirtualBusPort::unlink(name);
    options.rates = BitRates{1000000, fd ? 5000000u : 0u};
    options.fd = fd;
    options.clock = &clock;
  }
  ~BusFixture() { VirtualBusPort::unlink(name); }
  std::string name;
  ManualClock clock{1000000};
  VirtualBusOptions options;
};
}  // namespace

TEST_CASE("virtual bus broadcasts to every other port and not back to the sender", "[can][vbus]") {
  BusFixture bus("bcast");
  VirtualBusPort a(bus.name, bus.options), b(bus.name, bus.options), c(bus.name, bus.options);
  const std::uint8_t data[3] = {1, 2, 3};
  REQUIRE(a.send(makeFrame(0x123, data)) == SendStatus::kOk);
  bus.clock.advance(kNsPerMs);
  Frame f;
  REQUIRE(b.receive(f));
  CHECK(f.id() == 0x123);
  CHECK(f.size() == 3);
  CHECK(f.data()[2] == 3);
  REQUIRE(c.receive(f));
  CHECK(f.id() == 0x123);
  CHECK_FALSE(a.receive(f));
  CHECK_FALSE(b.receive(f));
  CHECK(a.statistics().tx_frames == 1);
  CHECK(b.statistics().rx_frames == 1);
}

TEST_CASE("frames pending together are arbitrated by id and take their exact wire time",
          "[can][vbus]") {
  BusFixture bus("arb");
  VirtualBusPort a(bus.name, bus.options), b(bus.name, bus.options), c(bus.name, bus.options),
      rx(bus.name, bus.options);
  const std::uint8_t d8[8] = {0x55, 0xAA, 1, 2, 3, 4, 5, 6};
  const Frame filler = makeFrame(0x700, d8), high = makeFrame(0x300, d8),
              low = makeFrame(0x080, {});
  const std::int64_t d_fill = exactFrameBits(filler).durationNs(bus.options.rates);
  const std::int64_t d_low = exactFrameBits(low).durationNs(bus.options.rates);
  const std::int64_t d_high = exactFrameBits(high).durationNs(bus.options.rates);
  // The filler takes the idle wire at once; while it is on the wire the other two queue up,
  // the higher id first, and arbitrate when it ends.
  const std::int64_t t0 = bus.clock.nowNs();
  REQUIRE(c.send(filler) == SendStatus::kOk);
  bus.clock.advance(10 * kNsPerUs);
  REQUIRE(a.send(high) == SendStatus::kOk);
  bus.clock.advance(10 * kNsPerUs);
  REQUIRE(b.send(low) == SendStatus::kOk);
  Frame f;
  bus.clock.set(t0 + d_fill);
  REQUIRE(rx.receive(f));
  CHECK(f.id() == 0x700);
  CHECK(f.timestamp_ns == t0 + d_fill);
  // Nothing arrives before the next frame's last bit.
  bus.clock.set(t0 + d_fill + d_low - 1);
  CHECK_FALSE(rx.receive(f));
  bus.clock.set(t0 + d_fill + d_low);
  REQUIRE(rx.receive(f));
  CHECK(f.id() == 0x080);  // the lower id won arbitration although queued later
  CHECK(f.timestamp_ns == t0 + d_fill + d_low);
  CHECK_FALSE(rx.receive(f));
  bus.clock.set(t0 + d_fill + d_low + d_high);
  REQUIRE(rx.receive(f));
  CHECK(f.id() == 0x300);
  CHECK(f.timestamp_ns == t0 + d_fill + d_low + d_high);
  // Busy time is the sum of the exact frame times.
  CHECK(rx.busyNs() == d_fill + d_low + d_high);
}

TEST_CASE("measured bus load equals busy time over elapsed time", "[can][vbus]") {
  BusFixture bus("load");
  VirtualBusPort tx(bus.name, bus.options), rx(bus.name, bus.options);
  BusLoadMeter meter(rx);
  const std::uint8_t d8[8] = {0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE, 0xF0};
  std::int64_t expected_busy = 0;
  for (int cycle = 0; cycle < 100; ++cycle) {
    for (int k = 0; k < 3; ++k) {
      const Frame f = makeFrame(0x181 + k, d8);
      expected_busy += exactFrameBits(f).durationNs(bus.options.rates);
      REQUIRE(tx.send(f) == SendStatus::kOk);
    }
    bus.clock.advance(kNsPerMs);
    Frame f;
    while (rx.receive(f)) {
    }
  }
  const double load = meter.sample();
  CHECK(load == Approx(static_cast<double>(expected_busy) / (100.0 * kNsPerMs)).epsilon(1e-9));
  // Three 8-byte frames per ms: between the unstuffed 111 us and the worst-case 135 us each.
  CHECK(load > 3 * 111e-6 / 1e-3);
  CHECK(load < 3 * 135e-6 / 1e-3);
}

TEST_CASE("CAN FD frames use the data rate and are refused on a classical bus", "[can][vbus]") {
  BusFixture fdbus("fd", true);
  VirtualBusPort a(fdbus.name, fdbus.options), b(fdbus.name, fdbus.options);
  std::uint8_t d[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const Frame f = makeFdFrame(0x181, d);
  const std::int64_t t0 = fdbus.clock.nowNs();
  REQUIRE(a.send(f) == SendStatus::kOk);
  fdbus.clock.set(t0 + exactFrameBits(f).durationNs(fdbus.options.rates));
  Frame got;
  REQUIRE(b.receive(got));
  CHECK(got.fd);
  CHECK(got.size() == 12);
  CHECK(got.data()[11] == 12);
  BusFixture classic("classic");
  VirtualBusPort c(classic.name, classic.options);
  CHECK(c.send(f) == SendStatus::kInvalidFrame);
}

TEST_CASE("attaching with another bit rate is refused with both figures", "[can][vbus]") {
  BusFixture bus("mismatch");
  VirtualBusPort a(bus.name, bus.options);
  VirtualBusOptions other = bus.options;
  other.rates.nominal = 500000;
  try {
    VirtualBusPort b(bus.name, other);
    FAIL("attach should have thrown");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    CHECK(what.find("500000") != std::string::npos);
    CHECK(what.find("1000000") != std::string::npos);
    CHECK(what.find(bus.name) != std::string::npos);
  }
}

TEST_CASE("a reader that falls behind the ring counts what it lost", "[can][vbus]") {
  BusFixture bus("lap");
  VirtualBusPort tx(bus.name, bus.options), rx(bus.name, bus.options);
  const int total = VirtualBusPort::kRingSize + 100;
  int sent = 0;
  while (sent < total) {
    for (int k = 0; k < 32 && sent < total; ++k, ++sent)
      REQUIRE(tx.send(makeFrame(0x100, {})) == SendStatus::kOk);
    bus.clock.advance(10 * kNsPerMs);
    tx.pump();
  }
  Frame f;
  int got = 0;
  while (rx.receive(f)) ++got;
  CHECK(got == VirtualBusPort::kRingSize);
  CHECK(rx.statistics().rx_overflow == 100);
}

TEST_CASE("two processes exchange frames over the same named bus", "[can][vbus]") {
  const std::string name = uniqueBus("fork");
  VirtualBusPort::unlink(name);
  VirtualBusOptions options;  // monotonic clock: real processes share no manual clock
  options.rates = BitRates{1000000, 0};
  {
    VirtualBusPort parent(name, options);
    int ready[2];
    REQUIRE(pipe(ready) == 0);
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      int code = 1;
      try {
        VirtualBusPort port(name, options);
        const char byte = 'r';
        if (write(ready[1], &byte, 1) != 1) _exit(3);
        // Echo frames 0x200+k back as 0x300+k; stop on 0x7FF.
        Frame f;
        for (long spins = 0; spins < 200000000L; ++spins) {
          if (!port.receive(f)) continue;
          if (f.id() == 0x7FF) {
            code = 0;
            break;
          }
          Frame reply = f;
          reply.raw.can_id = 0x300 + (f.id() - 0x200);
          while (port.send(reply) == SendStatus::kQueueFull) {
          }
        }
      } catch (...) {
        code = 2;
      }
      _exit(code);
    }
    char byte = 0;
    REQUIRE(read(ready[0], &byte, 1) == 1);
    Frame f;
    int echoed = 0;
    for (int k = 0; k < 10; ++k) {
      const std::uint8_t d[1] = {static_cast<std::uint8_t>(k)};
      REQUIRE(parent.send(makeFrame(0x200 + k, d)) == SendStatus::kOk);
      for (long spins = 0; spins < 50000000L && echoed <= k; ++spins) {
        if (parent.receive(f) && f.id() >= 0x300) {
          CHECK(f.id() == 0x300u + k);
          CHECK(f.data()[0] == k);
          ++echoed;
        }
      }
    }
    CHECK(echoed == 10);
    REQUIRE(parent.send(makeFrame(0x7FF, {})) == SendStatus::kOk);
    int status = 0;
    while (waitpid(child, &status, WNOHANG) == 0) {
      parent.pump();
      usleep(100);
    }
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    close(ready[0]);
    close(ready[1]);
  }
  VirtualBusPort::unlink(name);
}

TEST_CASE("a shared clock drives the virtual bus in lockstep across processes", "[can][vbus][clock]") {
  const std::string clock_name = uniqueBus("clk"), bus_name = uniqueBus("clkbus");
  SharedClock::unlink(clock_name);
  VirtualBusPort::unlink(bus_name);
  SharedClock clock(clock_name, 5 * kNsPerS);
  VirtualBusOptions options;
  options.clock = &clock;
  VirtualBusPort parent(bus_name, options);
  int ready[2];
  REQUIRE(pipe(ready) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    SharedClock child_clock(clock_name);
    VirtualBusOptions child_options;
    child_options.clock = &child_clock;
    VirtualBusPort port(bus_name, child_options);
    const char byte = child_clock.nowNs() == 5 * kNsPerS ? 'r' : 'x';
    if (write(ready[1], &byte, 1) != 1) _exit(3);
    // The frame is sent at simulated 5 s; report the simulated time it was seen at.
    Frame f;
    for (long spins = 0; spins < 200000000L; ++spins) {
      if (port.receive(f)) {
        const std::int64_t wire = exactFrameBits(makeFrame(0x080, {})).durationNs(child_options.rates);
        _exit(f.timestamp_ns - 5 * kNsPerS == wire && child_clock.nowNs() >= f.timestamp_ns ? 0 : 4);
      }
    }
    _exit(5);
  }
  char byte = 0;
  REQUIRE(read(ready[0], &byte, 1) == 1);
  CHECK(byte == 'r');  // the child saw the parent's time
  REQUIRE(parent.send(makeFrame(0x080, {})) == SendStatus::kOk);  // a SYNC at simulated 5 s
  // Simulated time moves in 10 us steps; the child may see the frame only after its wire time.
  int status = 0;
  for (int i = 0; i < 100000 && waitpid(child, &status, WNOHANG) == 0; ++i) {
    if (clock.nowNs() < 5 * kNsPerS + kNsPerMs) clock.advance(10 * kNsPerUs);
    parent.pump();
    usleep(50);
  }
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  close(ready[0]);
  close(ready[1]);
  SharedClock::unlink(clock_name);
  VirtualBusPort::unlink(bus_name);
}
