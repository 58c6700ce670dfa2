// ius-control's telemetry writer: the run folder's columns, numbers that read back to the same
// bits, NaN without a surface, a full ring that drops and counts instead of blocking, and no
// allocation on the RT side.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "apps/control/telemetry_writer.hpp"
#include "control/runtime/command.hpp"
#include "support/alloc_counter.hpp"

using namespace ius;

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path scratchDir(const char* name) {
  return std::filesystem::temp_directory_path() /
         (std::string(name) + "-" + std::to_string(::getpid()));
}

}  // namespace

TEST_CASE("telemetry writer: rows in the run folder's columns read back exactly",
          "[apps][telemetry]") {
  apps::TelemetryRow row;
  row.t_s = 1.234;
  row.cycle = 1234;
  row.mode = static_cast<std::uint8_t>(runtime::CommandType::kContact);
  row.restarted = false;
  row.safety = static_cast<std::uint8_t>(safety::SafetyState::kRetreat);
  row.in_contact = true;
  row.force_n = 0.1 + 0.2;  // not a short decimal
  for (int i = 0; i < 7; ++i) {
    row.q[i] = std::sqrt(2.0) * (i + 1);
    row.tau[i] = -1.0 / (i + 3);
  }
  row.rho = {0.001, -0.002, 1e-300, 3.5};
  row.rho_d = {0.0, 0.0, -0.004, 0.1};
  const std::string line = apps::formatTelemetryRow(row);
  const auto cells = splitCsv(line);
  const auto header = splitCsv(apps::kTelemetryHeader);
  REQUIRE(header.size() == 42);
  REQUIRE(cells.size() == header.size());
  CHECK(cells[2] == "contact");
  CHECK(cells[3] == "retreat");
  CHECK(cells[4] == "retreat");
  CHECK(cells[5] == "1");
  CHECK(std::strtod(cells[6].c_str(), nullptr) == row.force_n);  // bit for bit
  for (int i = 0; i < 7; ++i) {
    CHECK(std::strtod(cells[7 + i].c_str(), nullptr) == row.q[i]);
    CHECK(std::strtod(cells[14 + i].c_str(), nullptr) == row.tau[i]);
  }
  CHECK(std::strtod(cells[29].c_str(), nullptr) == 1e-300);
  CHECK(cells[33] == "-0.004");
  CHECK(cells[38] == "1");  // tcp_qw of the identity

  row.restarted = true;
  row.rho.fill(std::numeric_limits<double>::quiet_NaN());
  const auto latched = splitCsv(apps::formatTelemetryRow(row));
  CHECK(latched[3] == "restarted");
  CHECK(latched[27] == "nan");
  CHECK(latched[30] == "nan");

  apps::SafetyEventRow event;
  event.t_s = 0.5;
  event.cycle = 500;
  event.watch = safety::Watch::kContactForce;
  event.action = safety::Reaction::kRetreat;
  event.value = 3.25;
  event.limit = 3.0;
  CHECK(apps::formatSafetyEventRow(event) == "0.5,500,contact_force,3.25,3,retreat");
}

TEST_CASE("telemetry writer: a full ring drops and counts and the RT side allocates nothing",
          "[apps][telemetry]") {
  const auto dir = scratchDir("ius-telemetry");
  {
    apps::TelemetryWriter writer(dir, 4, 2);  // no writer thread: the rings fill
    apps::TelemetryRow row;
    apps::SafetyEventRow event;
    testing::AllocationCounter counter;
    int accepted = 0, events_accepted = 0;
    for (int i = 0; i < 10; ++i) {
      row.cycle = static_cast<std::uint64_t>(i);
      accepted += writer.pushRow(row) ? 1 : 0;
      events_accepted += writer.pushEvent(event) ? 1 : 0;
    }
    CHECK(counter.count() == 0);
    CHECK(accepted == 4);
    CHECK(events_accepted == 2);
    const apps::TelemetryTotals totals = writer.stop();
    CHECK(totals.rows_written == 4);
    CHECK(totals.rows_dropped == 6);
    CHECK(totals.events_written == 2);
    CHECK(totals.events_dropped == 8);
  }
  std::istringstream telemetry(slurp(dir / "telemetry.csv"));
  std::string line;
  std::getline(telemetry, line);
  CHECK(line == apps::kTelemetryHeader);
  int rows = 0;
  while (std::getline(telemetry, line)) {
    CHECK(splitCsv(line)[1] == std::to_string(rows));  // the first four, in order
    ++rows;
  }
  CHECK(rows == 4);
  CHECK(slurp(dir / "safety_events.csv").rfind(std::string(apps::kSafetyEventsHeader) + "\n", 0) ==
        0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("telemetry writer: an unwritable directory is an error naming it", "[apps][telemetry]") {
  const std::filesystem::path file = scratchDir("ius-telemetry-file");
  std::ofstream(file) << "not a directory";
  try {
    apps::TelemetryWriter writer(file / "sub");
    FAIL("no error");
  } catch (const std::runtime_error& error) {
    CHECK(std::string(error.what()).find(file.string()) != std::string::npos);
  }
  std::filesystem::remove(file);
}
