// Issue 16 items 8 and 6 as processes: ius-sim and ius-control with --candump DIR each write
// one can-utils log per bus; the two logs of a bus agree (each records what its side sent and
// everything it received); python3-can reads them; the control side's log ends with NMT Enter
// Pre-operational to the node after its category-1 stop, confirmed by the node's heartbeat.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "board/board.hpp"
#include "drivers/can/candump_log.hpp"
#include "orchestrator/sim_session.hpp"

namespace {

std::string runCommand(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) out += buffer;
  pclose(pipe);
  return out;
}

}  // namespace

TEST_CASE("processes: --candump records every bus on both sides", "[multiprocess][issue16]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ius_candump_" + std::to_string(getpid()));
  fs::remove_all(dir);
  ius::orchestrator::SimSessionOptions options;
  options.sim_binary = IUS_SIM_BIN;
  options.control_binary = IUS_CONTROL_BIN;
  options.board_dir = std::string(IUS_BOARDS_DIR) + "/sim";
  options.duration_s = 2.0;
  options.sim_args = {"--candump", (dir / "sim").string()};
  options.control_args = {"--candump", (dir / "control").string()};
  ius::orchestrator::SessionOutcome outcome;
  {
    ius::orchestrator::SimSession session(options);
    session.waitUntilSimTime(0.3);
    CHECK(session.sendCommand("reset").rfind("ok reset", 0) == 0);
    outcome = session.finish();
  }
  INFO("control.err: " << outcome.control_stderr);
  INFO("sim.err: " << outcome.sim_stderr);
  CHECK(outcome.sim_exit == 0);
  CHECK(outcome.control_exit == 0);
  CHECK(outcome.control_stderr.find("NMT pre-operational reported by every node") !=
        std::string::npos);
  CHECK(outcome.control.number("candump_frames_dropped") == 0);

  const ius::board::Board board = ius::board::loadBoard(options.board_dir);
  for (const auto& bus : board.buses) {
    INFO("bus " << bus.name);
    REQUIRE(fs::exists(dir / "control" / (bus.name + ".log")));
    REQUIRE(fs::exists(dir / "sim" / (bus.name + ".log")));
  }
  // Joint 1's bus from the control side: classic PDOs, then the shutdown.
  const auto control = ius::can::readCandumpFile((dir / "control" / "arm_a.log").string());
  const auto sim = ius::can::readCandumpFile((dir / "sim" / "arm_a.log").string());
  int syncs = 0, rpdos = 0, tpdo1 = 0, tpdo2 = 0, identity_reads = 0;
  std::size_t last_rpdo = 0, preop_at = 0;
  for (std::size_t i = 0; i < control.size(); ++i) {
    const ius::can::Frame& f = control[i].frame;
    CHECK(control[i].interface == "arm_a");
    CHECK_FALSE(f.fd);
    CHECK(f.size() <= 8);
    syncs += f.id() == 0x080;
    if (f.id() == 0x201) ++rpdos, last_rpdo = i;
    tpdo1 += f.id() == 0x181 && f.size() == 8;
    tpdo2 += f.id() == 0x281 && f.size() == 4;
    identity_reads +=
        f.id() == 0x601 && f.data()[0] == 0x40 && f.data()[1] == 0x18 && f.data()[2] == 0x10;
    if (f.id() == 0x000 && f.size() == 2 && f.data()[0] == 0x80 && f.data()[1] == 1) preop_at = i;
  }
  CHECK(syncs > 1000);
  CHECK(rpdos > 1000);
  CHECK(tpdo1 > 1000);
  CHECK(tpdo2 == tpdo1);
  CHECK(identity_reads == 2);
  REQUIRE(preop_at > 0);
  CHECK(preop_at > last_rpdo);  // no RPDO after the NMT command
  bool confirmed = false;
  for (std::size_t i = preop_at; i < control.size(); ++i) {
    const ius::can::Frame& f = control[i].frame;
    confirmed = confirmed || (f.id() == 0x701 && f.data()[0] == 0x7F);
  }
  CHECK(confirmed);
  // The simulator's log of the same bus saw the same exchange (same simulated clock).
  int sim_tpdo1 = 0;
  bool sim_preop = false;
  for (const auto& e : sim) {
    sim_tpdo1 += e.frame.id() == 0x181;
    sim_preop = sim_preop || (e.frame.id() == 0x000 && e.frame.data()[0] == 0x80);
  }
  CHECK(sim_tpdo1 >= tpdo1);
  CHECK(sim_preop);
  // python3-can reads the control side's log line for line.
  const std::string count = runCommand(
      "/usr/bin/python3 -c \"import can,sys; print(sum(1 for m in "
      "can.CanutilsLogReader(sys.argv[1])))\" " +
      (dir / "control" / "arm_a.log").string() + " 2>&1");
  INFO("python-can: " << count);
  CHECK(std::stoul(count) == control.size());
  fs::remove_all(dir);
}
