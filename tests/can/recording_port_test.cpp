// The recording decorator (recording_port.hpp): what a port sends and receives lands in one
// candump log per bus, read back by our reader and by python3-can; the decorator's send and
// receive do not allocate; a full tap drops copies, never frames.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "drivers/can/candump_log.hpp"
#include "drivers/can/recording_port.hpp"
#include "drivers/can/virtual_bus.hpp"
#include "support/alloc_counter.hpp"

using namespace ius::can;

namespace {
std::string runCommand(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) out += buffer;
  const int status = pclose(pipe);
  if (status != 0) out += "EXIT " + std::to_string(status);
  return out;
}
}  // namespace

TEST_CASE("the recording port logs what it sends and receives, one log per bus",
          "[can][candump][recording]") {
  const std::string tag = std::to_string(getpid());
  const std::string dir = "/tmp/ius_rec_" + tag;
  std::filesystem::remove_all(dir);
  VirtualBusPort::unlink("rec_a_" + tag);
  VirtualBusPort::unlink("rec_b_" + tag);
  ManualClock clock(1700000000 * kNsPerS);
  VirtualBusOptions options;
  options.clock = &clock;
  VirtualBusPort a(("rec_a_" + tag), options), a_peer(("rec_a_" + tag), options);
  VirtualBusPort b(("rec_b_" + tag), options), b_peer(("rec_b_" + tag), options);
  {
    CandumpRecorder recorder(dir);
    RecordingPort recorded_a(a, recorder.addBus("arm_a"), clock);
    RecordingPort recorded_b(b, recorder.addBus("ft"), clock);
    recorder.start();
    const std::uint8_t d[2] = {0xBE, 0xEF};
    const std::uint8_t req[1] = {0x02};
    REQUIRE(recorded_a.send(makeFrame(0x201, d)) == SendStatus::kOk);
    REQUIRE(recorded_b.send(makeFrame(0x020, req)) == SendStatus::kOk);
    clock.advance(kNsPerMs);
    a_peer.send(makeFrame(0x181, d));
    clock.advance(kNsPerMs);
    Frame f;
    REQUIRE(recorded_a.receive(f));
    CHECK(f.id() == 0x181);  // the protocol sees the frame as it came
    CHECK_FALSE(recorded_b.receive(f));
    recorder.stop();
    CHECK(recorder.framesWritten() == 3);
    CHECK(recorder.framesDropped() == 0);
    CHECK(recorder.pathOf("arm_a") == dir + "/arm_a.log");
  }
  const auto entries = readCandumpFile(dir + "/arm_a.log");
  REQUIRE(entries.size() == 2);
  CHECK(entries[0].interface == "arm_a");
  CHECK(entries[0].frame.id() == 0x201);
  CHECK(entries[0].frame.timestamp_ns == 1700000000 * kNsPerS);  // queued then
  CHECK(entries[1].frame.id() == 0x181);
  CHECK(entries[1].frame.data()[1] == 0xEF);
  // The receive stamp is the end of the frame on the wire.
  CHECK(entries[1].frame.timestamp_ns > 1700000000 * kNsPerS + kNsPerMs);
  CHECK(entries[1].frame.timestamp_ns < 1700000000 * kNsPerS + 2 * kNsPerMs);
  const auto ft = readCandumpFile(dir + "/ft.log");
  REQUIRE(ft.size() == 1);
  CHECK(ft[0].frame.id() == 0x020);

  // python3-can reads the same log: ids, data, times and the bus as the channel.
  const std::string script = dir + "/read.py";
  std::ofstream(script) << "import can,sys\n"
                           "for m in can.CanutilsLogReader(sys.argv[1]):\n"
                           "    print('%X %s %.6f %s' % (m.arbitration_id, m.data.hex().upper(), "
                           "m.timestamp, m.channel))\n";
  const std::string out = runCommand("/usr/bin/python3 " + script + " " + dir + "/arm_a.log 2>&1");
  INFO(out);
  std::istringstream lines(out);
  std::string id, data, channel;
  double ts = 0;
  REQUIRE(lines >> id >> data >> ts >> channel);
  CHECK(id == "201");
  CHECK(data == "BEEF");
  CHECK(ts == Approx(1700000000.0).margin(1e-6));
  CHECK(channel == "arm_a");
  REQUIRE(lines >> id >> data >> ts >> channel);
  CHECK(id == "181");
  CHECK(ts == Approx(entries[1].frame.timestamp_ns / 1e9).margin(2e-6));
  CHECK_FALSE(lines >> id);
  std::filesystem::remove_all(dir);
  VirtualBusPort::unlink("rec_a_" + tag);
  VirtualBusPort::unlink("rec_b_" + tag);
}

TEST_CASE("a full tap drops the copy, never the frame, and recording does not allocate",
          "[can][candump][recording][rt]") {
  const std::string tag = std::to_string(getpid());
  VirtualBusPort::unlink("rec_full_" + tag);
  ManualClock clock(kNsPerS);
  VirtualBusOptions options;
  options.clock = &clock;
  VirtualBusPort a("rec_full_" + tag, options), peer("rec_full_" + tag, options);
  FrameTap tap(4);
  RecordingPort recorded(a, tap, clock);
  const std::uint8_t d[1] = {1};
  SendStatus statuses[6];
  const std::size_t allocations = ius::testing::countAllocations([&] {
    for (int i = 0; i < 6; ++i) {
      statuses[i] = recorded.send(makeFrame(0x100 + i, d));
      clock.advance(200 * kNsPerUs);
    }
  });
  CHECK(allocations == 0);
  for (const SendStatus s : statuses) CHECK(s == SendStatus::kOk);
  CHECK(tap.dropped() == 2);
  Frame f;
  int copies = 0;
  while (tap.pop(f)) CHECK(f.id() == 0x100u + copies++);
  CHECK(copies == 4);
  int delivered = 0;
  while (peer.receive(f)) ++delivered;
  CHECK(delivered == 6);  // every frame went out
  VirtualBusPort::unlink("rec_full_" + tag);
}
