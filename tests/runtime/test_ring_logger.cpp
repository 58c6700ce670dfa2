#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "control/runtime/ring_logger.hpp"
#include "support/alloc_counter.hpp"

using ius::runtime::LogRecord;
using ius::runtime::RingLogger;

namespace {

std::filesystem::path tempPath(const char* what) {
  return std::filesystem::temp_directory_path() /
         ("ius-test-" + std::string(what) + "-" + std::to_string(getpid()) + ".log");
}

LogRecord recordFor(std::uint64_t cycle) {
  LogRecord record;
  record.time_ns = static_cast<std::int64_t>(cycle) * 1000;
  record.cycle = cycle;
  record.kind = 7;
  record.count = 2;
  record.values[0] = static_cast<double>(cycle) * 0.5;
  record.values[1] = -static_cast<double>(cycle);
  return record;
}

std::vector<std::string> lines(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::vector<std::string> result;
  for (std::string line; std::getline(file, line);) result.push_back(line);
  return result;
}

}  // namespace

TEST_CASE("ring logger: a full ring counts every dropped record", "[runtime][logger]") {
  RingLogger logger(64);
  std::uint64_t refused = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    if (!logger.log(recordFor(i))) ++refused;
  }
  const auto totals = logger.totals();
  CHECK(totals.logged == 64);
  CHECK(totals.dropped == 936);
  CHECK(refused == 936);
  // What is drained is the first 64, in order and intact.
  const auto path = tempPath("logger-full");
  std::FILE* file = std::fopen(path.c_str(), "w");
  REQUIRE(file != nullptr);
  CHECK(logger.drainTo(file) == 64);
  std::fclose(file);
  const auto written = lines(path);
  REQUIRE(written.size() == 64);
  CHECK(written[0] == "0 0 7 0 -0");
  CHECK(written[63] == "63000 63 7 31.5 -63");
  std::filesystem::remove(path);
}

TEST_CASE("ring logger: with a slow consumer every record is written or counted dropped",
          "[runtime][logger]") {
  const auto path = tempPath("logger-slow");
  RingLogger logger(128);
  logger.start(path, 1);
  // The producer outpaces the drain thread (which sleeps between drains once empty, and
  // formats text): bursts of 1000 records, a short pause, repeated.
  constexpr std::uint64_t kRecords = 20'000;
  std::uint64_t refused = 0;
  for (std::uint64_t i = 0; i < kRecords; ++i) {
    if (!logger.log(recordFor(i))) ++refused;
    if (i % 1000 == 999) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto totals = logger.stop();
  CHECK(totals.logged + totals.dropped == kRecords);
  CHECK(totals.dropped > 0);  // formatting text cannot keep up with a burst of 1000 pushes
  CHECK(totals.dropped == refused);
  CHECK(totals.written == totals.logged);
  const auto written = lines(path);
  REQUIRE(written.size() == totals.written + 2);  // header and trailer
  CHECK(written.front().rfind("# time_ns", 0) == 0);
  CHECK(written.back() == "# dropped " + std::to_string(totals.dropped) + " of " +
                              std::to_string(kRecords) + " records (ring capacity 128)");
  // Written records are intact and in increasing cycle order (drops leave gaps, not swaps).
  long long previous = -1;
  std::uint64_t bad = 0;
  for (std::size_t i = 1; i + 1 < written.size(); ++i) {
    std::istringstream fields(written[i]);
    long long time_ns, cycle;
    unsigned kind;
    double a, b;
    fields >> time_ns >> cycle >> kind >> a >> b;
    if (!fields || time_ns != cycle * 1000 || kind != 7 || a != cycle * 0.5 || b != -cycle ||
        cycle <= previous) {
      ++bad;
    }
    previous = cycle;
  }
  CHECK(bad == 0);
  std::filesystem::remove(path);
}

TEST_CASE("ring logger: log() allocates nothing, full or not", "[runtime][logger]") {
  RingLogger logger(16);
  const LogRecord record = recordFor(1);
  CHECK(ius::testing::countAllocations([&] {
          for (int i = 0; i < 100; ++i) logger.log(record);
        }) == 0);
  CHECK(logger.totals().dropped == 84);
}

TEST_CASE("ring logger: an unwritable path is refused naming it", "[runtime][logger]") {
  RingLogger logger(16);
  CHECK_THROWS_WITH(logger.start("/nonexistent-dir/x.log"),
                    Catch::Contains("/nonexistent-dir/x.log"));
}
