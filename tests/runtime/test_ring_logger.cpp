#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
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
  // Comment lines: the run header, "# dropped ... here" notes, the trailer; the rest records.
  std::vector<std::string> written;
  std::vector<std::string> comments;
  for (auto& line : lines(path)) (line.rfind("#", 0) == 0 ? comments : written).push_back(line);
  REQUIRE(written.size() == totals.written);
  REQUIRE(comments.size() >= 4);
  CHECK(comments[0].rfind("# run ", 0) == 0);
  CHECK(comments[1].rfind("# time_ns", 0) == 0);
  CHECK(comments.back() == "# dropped " + std::to_string(totals.dropped) + " of " +
                               std::to_string(kRecords) + " records (ring capacity 128)");
  // Each gap is noted where it is, and the notes add up to the total.
  std::uint64_t noted = 0;
  for (const auto& comment : comments) {
    unsigned long long here = 0, in_all = 0;
    if (std::sscanf(comment.c_str(), "# dropped %llu records here (ring full), %llu in all", &here,
                    &in_all) == 2) {
      noted += here;
      CHECK(in_all == noted);
    }
  }
  CHECK(noted == totals.dropped);
  // Written records are intact and in increasing cycle order (drops leave gaps, not swaps).
  long long previous = -1;
  std::uint64_t bad = 0;
  for (std::size_t i = 0; i < written.size(); ++i) {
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

namespace {

// A fresh directory per test: rotation touches <log>.1 .. <log>.K beside the log.
std::filesystem::path freshDir(const char* what) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ius-test-" + std::string(what) + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<std::uint64_t> cyclesIn(const std::filesystem::path& path) {
  std::vector<std::uint64_t> cycles;
  for (const auto& line : lines(path)) {
    if (line.rfind("#", 0) == 0) continue;
    std::istringstream fields(line);
    long long time_ns;
    std::uint64_t cycle;
    fields >> time_ns >> cycle;
    cycles.push_back(cycle);
  }
  return cycles;
}

std::size_t countLinesStartingWith(const std::filesystem::path& path, const std::string& prefix) {
  std::size_t count = 0;
  for (const auto& line : lines(path)) count += line.rfind(prefix, 0) == 0;
  return count;
}

}  // namespace

TEST_CASE("ring logger: a restart appends to the log and marks the new run", "[runtime][logger]") {
  const auto dir = freshDir("logger-restart");
  const auto path = dir / "control-rt.log";
  for (int run = 0; run < 2; ++run) {
    RingLogger logger(256);
    ius::runtime::LogFileOptions options;
    options.run_id = "run" + std::to_string(run);
    options.poll_interval_ms = 1;
    logger.start(path, options);
    CHECK(logger.runId() == options.run_id);
    for (std::uint64_t i = 0; i < 10; ++i) logger.log(recordFor(100 * run + i));
    const auto totals = logger.stop();
    CHECK(totals.written == 10);
  }
  // Both runs are in the file, in order: the second start did not truncate the first.
  const auto cycles = cyclesIn(path);
  REQUIRE(cycles.size() == 20);
  CHECK(cycles.front() == 0);
  CHECK(cycles[9] == 9);
  CHECK(cycles[10] == 100);
  CHECK(cycles.back() == 109);
  CHECK(countLinesStartingWith(path, "# run run0 started") == 1);
  CHECK(countLinesStartingWith(path, "# run run1 started") == 1);
  CHECK(countLinesStartingWith(path, "# run run0 ended") == 1);
  CHECK(countLinesStartingWith(path, "# run run1 ended") == 1);
  CHECK_FALSE(std::filesystem::exists(ius::runtime::rotatedLogPath(path, 1)));
  std::filesystem::remove_all(dir);
}

TEST_CASE("ring logger: rotates by size and keeps the last K files", "[runtime][logger]") {
  const auto dir = freshDir("logger-rotate");
  const auto path = dir / "control-rt.log";
  constexpr std::uint64_t kMaxBytes = ius::runtime::kMinLogFileBytes;
  constexpr int kKeep = 2;
  constexpr std::uint64_t kRecords = 2000;  // ~25 B each: about 12 files' worth
  RingLogger logger(4096);
  ius::runtime::LogFileOptions options;
  options.max_file_bytes = kMaxBytes;
  options.keep_files = kKeep;
  options.run_id = "rotation-test";
  options.poll_interval_ms = 1;
  logger.start(path, options);
  for (std::uint64_t i = 0; i < kRecords; ++i) REQUIRE(logger.log(recordFor(i)));
  const auto totals = logger.stop();
  CHECK(totals.written == kRecords);
  CHECK(totals.dropped == 0);
  CHECK(totals.rotations >= 8);

  // The current file and exactly K rotated ones, none above the limit, each with a header.
  const auto newest = ius::runtime::rotatedLogPath(path, 1);
  const auto oldest = ius::runtime::rotatedLogPath(path, kKeep);
  REQUIRE(std::filesystem::exists(newest));
  REQUIRE(std::filesystem::exists(oldest));
  CHECK_FALSE(std::filesystem::exists(ius::runtime::rotatedLogPath(path, kKeep + 1)));
  for (const auto& file : {path, newest, oldest}) {
    CHECK(std::filesystem::file_size(file) <= kMaxBytes);
    CHECK(lines(file).front().rfind("# run rotation-test ", 0) == 0);
  }
  // Oldest to newest, the kept files hold the last records without a gap, ending with the last.
  std::vector<std::uint64_t> cycles;
  for (const auto& file : {oldest, newest, path}) {
    const auto part = cyclesIn(file);
    cycles.insert(cycles.end(), part.begin(), part.end());
  }
  REQUIRE(!cycles.empty());
  CHECK(cycles.back() == kRecords - 1);
  std::uint64_t gaps = 0;
  for (std::size_t i = 1; i < cycles.size(); ++i) gaps += cycles[i] != cycles[i - 1] + 1;
  CHECK(gaps == 0);
  CHECK(cycles.front() > 0);  // the first files were rotated away
  CHECK(countLinesStartingWith(path, "# dropped 0 of 2000 records") == 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("ring logger: a log already at the limit is rotated before the new run",
          "[runtime][logger]") {
  const auto dir = freshDir("logger-full-start");
  const auto path = dir / "control-rt.log";
  {
    std::ofstream previous(path);
    previous << "# run previous started\n" << std::string(5000, 'x') << "\n";
  }
  RingLogger logger(64);
  ius::runtime::LogFileOptions options;
  options.max_file_bytes = ius::runtime::kMinLogFileBytes;
  options.keep_files = 3;
  options.run_id = "next";
  logger.start(path, options);
  logger.log(recordFor(1));
  logger.stop();
  // The previous run's evidence is kept whole in <log>.1; the new run starts a fresh file.
  CHECK(countLinesStartingWith(ius::runtime::rotatedLogPath(path, 1), "# run previous") == 1);
  CHECK(lines(path).front().rfind("# run next started", 0) == 0);
  CHECK(cyclesIn(path) == std::vector<std::uint64_t>{1});
  std::filesystem::remove_all(dir);
}

TEST_CASE("ring logger: bad file options are refused naming the option and value",
          "[runtime][logger]") {
  const auto dir = freshDir("logger-options");
  RingLogger logger(16);
  ius::runtime::LogFileOptions options;
  options.max_file_bytes = 100;
  CHECK_THROWS_WITH(logger.start(dir / "x.log", options), Catch::Contains("max_file_bytes = 100"));
  options.max_file_bytes = 0;
  options.keep_files = -1;
  CHECK_THROWS_WITH(logger.start(dir / "x.log", options), Catch::Contains("keep_files = -1"));
  std::filesystem::remove_all(dir);
}
