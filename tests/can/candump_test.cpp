// candump log format: our writer and parser against each other, against hand-written lines in
// the can-utils format, and against python3-can (the Debian package) in both directions.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "drivers/can/candump_log.hpp"
#include "drivers/can/virtual_bus.hpp"

using namespace ius::can;

namespace {
Frame stamped(Frame f, std::int64_t ns) {
  f.timestamp_ns = ns;
  return f;
}

std::vector<Frame> sampleFrames() {
  const std::uint8_t d4[4] = {0x11, 0x22, 0x33, 0x44};
  const std::uint8_t d2[2] = {0xDE, 0xAD};
  std::uint8_t d12[12];
  for (int i = 0; i < 12; ++i) d12[i] = static_cast<std::uint8_t>(0xA0 + i);
  Frame error;
  error.raw.can_id = CAN_ERR_FLAG | 0x40;  // bus-off
  error.raw.len = 8;
  return {stamped(makeFrame(0x123, d4), 1436509052249713000),
          stamped(makeExtendedFrame(0x12345678, d2), 1436509052250000000),
          stamped(makeRemoteFrame(0x7FF, 0), 1436509052251000000),
          stamped(makeRemoteFrame(0x100, 8), 1436509052251500000),
          stamped(makeFdFrame(0x181, d12), 1436509052252000000),
          stamped(makeFdFrame(0x0A0, d2, false), 1436509052252100000),
          stamped(makeFrame(0x000, {}), 1436509052253000000),
          stamped(error, 1436509052254000000)};
}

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

TEST_CASE("candump lines are formatted as can-utils writes them", "[can][candump]") {
  const auto frames = sampleFrames();
  CHECK(formatCandumpLine(frames[0], "can0") == "(1436509052.249713) can0 123#11223344");
  CHECK(formatCandumpLine(frames[1], "can0") == "(1436509052.250000) can0 12345678#DEAD");
  CHECK(formatCandumpLine(frames[2], "can0") == "(1436509052.251000) can0 7FF#R");
  CHECK(formatCandumpLine(frames[3], "can0") == "(1436509052.251500) can0 100#R8");
  CHECK(formatCandumpLine(frames[4], "can1") ==
        "(1436509052.252000) can1 181##1A0A1A2A3A4A5A6A7A8A9AAAB");
  CHECK(formatCandumpLine(frames[5], "can1") == "(1436509052.252100) can1 0A0##0DEAD");
  CHECK(formatCandumpLine(frames[6], "can0") == "(1436509052.253000) can0 000#");
  CHECK(formatCandumpLine(frames[7], "can0") ==
        "(1436509052.254000) can0 20000040#0000000000000000");
}

TEST_CASE("every frame kind survives format then parse", "[can][candump]") {
  for (const Frame& f : sampleFrames()) {
    std::string error;
    const auto entry = parseCandumpLine(formatCandumpLine(f, "vcan3"), &error);
    INFO(formatCandumpLine(f, "vcan3") << " " << error);
    REQUIRE(entry);
    CHECK(entry->interface == "vcan3");
    CHECK(entry->frame.raw.can_id == f.raw.can_id);
    CHECK(entry->frame.raw.len == f.raw.len);
    CHECK(entry->frame.fd == f.fd);
    CHECK(entry->frame.raw.flags == f.raw.flags);
    CHECK(entry->frame.timestamp_ns == f.timestamp_ns / 1000 * 1000);
    if (!f.isRemote()) CHECK(std::memcmp(entry->frame.raw.data, f.raw.data, f.raw.len) == 0);
  }
}

TEST_CASE("malformed candump lines are rejected with the reason", "[can][candump]") {
  const std::pair<const char*, const char*> bad[] = {
      {"1436509052.249713 can0 123#11", "'('"},
      {"(1436509052) can0 123#11", "'.'"},
      {"(1436509052.249713) can0 1234#11", "3 or 8 hex digits"},
      {"(1436509052.249713) can0 800#11", "exceeds 0x7FF"},
      {"(1436509052.249713) can0 123#1", "whole bytes"},
      {"(1436509052.249713) can0 123#112233445566778899", "whole bytes"},
      {"(1436509052.249713) can0 123#ZZ", "not hex"},
      {"(1436509052.249713) can0 123##1AABBCCDDEEFF001122", "valid FD length"},
      {"(1436509052.249713) can0 12G#11", "not hex"},
      {"(1436509052.249713) can0", "<interface> <frame>"},
  };
  for (const auto& [line, reason] : bad) {
    std::string error;
    INFO(line);
    CHECK_FALSE(parseCandumpLine(line, &error));
    CHECK(error.find(reason) != std::string::npos);
  }
}

TEST_CASE("python3-can reads our candump log and we read its log", "[can][candump][python]") {
  const std::string dir = "/tmp/ius_candump_" + std::to_string(getpid());
  const std::string ours = dir + "_ours.log", theirs = dir + "_theirs.log";
  const auto frames = sampleFrames();
  {
    CandumpWriter writer(ours);
    for (const Frame& f : frames) {
      if (!f.isError()) writer.write(f, "can0");
    }
  }
  // python-can prints what it parsed: arbitration id, flags, dlc, data, timestamp.
  const std::string script =
      "import can,sys\n"
      "for m in can.CanutilsLogReader(sys.argv[1]):\n"
      "    print('%X %d %d %d %d %d %s %.6f %s' % (m.arbitration_id, m.is_extended_id, m.is_fd,\n"
      "          m.bitrate_switch, m.is_remote_frame, m.dlc, m.data.hex().upper(), m.timestamp, "
      "m.channel))\n"
      "w = can.CanutilsLogWriter(sys.argv[2], channel='vcan0')\n"
      "w.on_message_received(can.Message(timestamp=1500000000.5, arbitration_id=0x181, "
      "is_extended_id=False, data=[1,2,3,4,5,6,7,8]))\n"
      "w.on_message_received(can.Message(timestamp=1500000000.75, arbitration_id=0x1ABCDE, "
      "is_extended_id=True, data=[9]))\n"
      "w.on_message_received(can.Message(timestamp=1500000001.0, arbitration_id=0x205, "
      "is_extended_id=False, is_fd=True, bitrate_switch=True, data=list(range(12))))\n"
      "w.stop()\n";
  const std::string script_path = dir + "_read.py";
  std::ofstream(script_path) << script;
  const std::string out =
      runCommand("/usr/bin/python3 " + script_path + " " + ours + " " + theirs + " 2>&1");
  INFO(out);
  std::istringstream lines(out);
  std::string line;
  int index = 0;
  for (const Frame& f : frames) {
    if (f.isError()) continue;
    REQUIRE(std::getline(lines, line));
    std::istringstream fields(line);
    std::string id, data, channel;
    int ext = 0, fd = 0, brs = 0, rtr = 0, dlc = 0;
    double ts = 0;
    fields >> std::hex >> id >> std::dec >> ext >> fd >> brs >> rtr >> dlc;
    // An empty payload prints as an empty field.
    std::string rest;
    std::getline(fields, rest);
    std::istringstream tail(rest);
    std::vector<std::string> parts;
    for (std::string p; tail >> p;) parts.push_back(p);
    REQUIRE(parts.size() >= 2);
    channel = parts.back();
    ts = std::stod(parts[parts.size() - 2]);
    data = parts.size() == 3 ? parts[0] : "";
    INFO("frame " << index << ": " << line);
    CHECK(std::stoul(id, nullptr, 16) == f.id());
    CHECK(ext == (f.isExtended() ? 1 : 0));
    CHECK(fd == (f.fd ? 1 : 0));
    CHECK(brs == ((f.raw.flags & CANFD_BRS) ? 1 : 0));
    CHECK(rtr == (f.isRemote() ? 1 : 0));
    if (!f.isRemote()) {
      CHECK(dlc == f.size());
      std::string hex;
      char b[3];
      for (int i = 0; i < f.size(); ++i) {
        std::snprintf(b, sizeof b, "%02X", f.data()[i]);
        hex += b;
      }
      CHECK(data == hex);
    }
    CHECK(ts == Approx(f.timestamp_ns / 1e9).margin(2e-6));
    CHECK(channel == "can0");
    ++index;
  }
  CHECK(index == 7);
  // And python-can's own log parses here.
  const auto entries = readCandumpFile(theirs);
  REQUIRE(entries.size() == 3);
  CHECK(entries[0].interface == "vcan0");
  CHECK(entries[0].frame.id() == 0x181);
  CHECK(entries[0].frame.size() == 8);
  CHECK(entries[0].frame.data()[7] == 8);
  CHECK(entries[0].frame.timestamp_ns == 1500000000500000000);
  CHECK(entries[1].frame.isExtended());
  CHECK(entries[1].frame.id() == 0x1ABCDE);
  CHECK(entries[2].frame.fd);
  CHECK((entries[2].frame.raw.flags & CANFD_BRS) != 0);
  CHECK(entries[2].frame.size() == 12);
  std::remove(ours.c_str());
  std::remove(theirs.c_str());
  std::remove(script_path.c_str());
}

TEST_CASE("the player replays a log with its original spacing", "[can][candump]") {
  std::vector<LogEntry> entries;
  for (const Frame& f : sampleFrames()) entries.push_back(LogEntry{"can0", f});
  entries.push_back(LogEntry{"can1", entries[0].frame});
  ManualClock clock(5 * kNsPerS);
  CandumpPlayerPort player(entries, "can0", clock);
  Frame f;
  REQUIRE(player.receive(f));  // the first frame plays at once
  CHECK(f.id() == 0x123);
  CHECK(f.timestamp_ns == 5 * kNsPerS);
  // The second is 287 us later in the log.
  clock.advance(286 * kNsPerUs);
  CHECK_FALSE(player.receive(f));
  clock.advance(1 * kNsPerUs);
  REQUIRE(player.receive(f));
  CHECK(f.id() == 0x12345678);
  clock.advance(kNsPerS);
  int rest = 0;
  while (player.receive(f)) ++rest;
  CHECK(rest == 6);  // the can1 entry is filtered out
  CHECK(player.finished());
}
