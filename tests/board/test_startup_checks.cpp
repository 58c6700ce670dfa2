// Issue 10 item 18: one set of start-up checks for every process, each printed on its own line,
// and a non-zero exit on any failure. `--check-rt` used to exit 0 and checked neither the URDF
// nor the bus load (an 89% bus board passed it; the real run refused it).
#include <cstdio>
#include <string>

#include <catch2/catch.hpp>

#include "apps/checks/startup_checks.hpp"
#include "board/board.hpp"
#include "board/board_error.hpp"
#include "board_variant.hpp"

namespace {

using namespace ius;
using apps::ProcessKind;
using apps::StartupCheck;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

const StartupCheck& check(const std::vector<StartupCheck>& checks, const std::string& name) {
  for (const auto& c : checks) {
    if (c.name == name) return c;
  }
  FAIL("no check named " << name);
  return checks.front();
}

bool has(const std::vector<StartupCheck>& checks, const std::string& name) {
  for (const auto& c : checks) {
    if (c.name == name) return true;
  }
  return false;
}

std::string printed(const std::vector<StartupCheck>& checks, int* exit_code = nullptr) {
  char* buffer = nullptr;
  std::size_t size = 0;
  FILE* out = open_memstream(&buffer, &size);
  const int code = apps::printStartupChecks(checks, out);
  std::fclose(out);
  std::string text(buffer, size);
  std::free(buffer);
  if (exit_code) *exit_code = code;
  return text;
}

// A development VM: two CPUs, no PREEMPT_RT, nothing isolated, no RT rlimits.
apps::HostFacts devVm(int rt_cpu, int rt_priority) {
  apps::HostFacts host;
  host.online_cpus = std::vector<int>{0, 1};
  host.allowed_cpus = std::vector<int>{0, 1};
  host.rt.rt_cpu = rt_cpu;
  host.rt.rt_priority = rt_priority;
  host.rt.uname_version = "#1 SMP PREEMPT_DYNAMIC Debian 6.1.0";
  host.rt.cmdline = "console=ttyS0 quiet";
  host.rt.memlock_bytes = 8192 * 1024;
  host.rt.sched_fifo_refusal = "Operation not permitted";
  return host;
}

// The RT box of deploy/docs/rt-box.md: four CPUs, 3 isolated, PREEMPT_RT, RT rlimits.
apps::HostFacts tunedRtBox(int rt_cpu, int rt_priority) {
  apps::HostFacts host;
  host.online_cpus = std::vector<int>{0, 1, 2, 3};
  host.allowed_cpus = std::vector<int>{3};
  host.rt.rt_cpu = rt_cpu;
  host.rt.rt_priority = rt_priority;
  host.rt.uname_version = "#1 SMP PREEMPT_RT Debian 6.1.76-1";
  host.rt.sys_realtime = "1\n";
  host.rt.isolated = "3\n";
  host.rt.nohz_full = "3\n";
  host.rt.cmdline = "ro isolcpus=3 nohz_full=3 rcu_nocbs=3 irqaffinity=0-2";
  host.rt.governor = "performance\n";
  host.rt.smt_active = "0\n";
  host.rt.memlock_bytes = runtime::kUnlimited;
  host.rt.rtprio = 95;
  host.rt.sched_fifo_refusal = "";
  return host;
}

}  // namespace

TEST_CASE("startup checks: the sim board passes for every process on this machine", "[startup]") {
  for (const ProcessKind kind :
       {ProcessKind::kControl, ProcessKind::kSim, ProcessKind::kPerception}) {
    const auto checks = apps::runStartupChecks(test::simBoardDir(), kind);
    int code = -1;
    const std::string text = printed(checks, &code);
    INFO(text);
    CHECK(code == 0);
    CHECK(apps::startupChecksPassed(checks));
    CHECK(check(checks, "board").ok);
    CHECK(check(checks, "model").ok);
    CHECK(has(checks, "bus.arm_a") == (kind != ProcessKind::kPerception));
    CHECK(has(checks, "rt_cpu") == (kind == ProcessKind::kControl));
    CHECK(has(checks, "rt.preempt_rt") == (kind == ProcessKind::kControl));
  }
}

TEST_CASE("startup checks: each check is one line with name, status and detail", "[startup]") {
  const auto checks = apps::runStartupChecks(test::simBoardDir(), ProcessKind::kControl, devVm);
  int code = -1;
  const std::string text = printed(checks, &code);
  INFO(text);
  CHECK(code == 0);
  CHECK_THAT(text, StartsWith("board ok "));
  CHECK_THAT(text, Contains("\nmodel ok 7 joints 'panda_link0' to 'panda_link8' in panda.urdf"));
  CHECK_THAT(text, Contains("\nbus.arm_a ok bus 'arm_a'") && Contains("limit 70%"));
  CHECK_THAT(text, Contains("\nrt_cpu ok rt_cpu 1 (online CPUs 0-1)"));
  // No PREEMPT_RT on a development VM: reported, but the simulated board still starts.
  CHECK_THAT(text, Contains("\nrt.preempt_rt WARN ") && Contains("linux-image-rt-amd64"));
  CHECK_THAT(text, Contains("\nrt.rtprio WARN ") && Contains("SCHED_FIFO refused"));
  std::size_t lines = 0;
  for (const char c : text) lines += c == '\n';
  CHECK(lines == checks.size() + 1);
  CHECK_THAT(text, Contains("startup checks: ") && Contains(" 0 FAIL\n"));
}

TEST_CASE("startup checks: a 71.8% bus fails with its figure", "[startup][bus]") {
  // Joints 1 and 2 on arm_a (classical 1 Mbit/s) at 1 kHz: 718 of 1000 us on the wire.
  const auto dir =
      test::simBoardVariant("bus_72", {{"bus: arm_b, node_id: 2", "bus: arm_a, node_id: 2"}});
  const auto checks = apps::runStartupChecks(dir, ProcessKind::kControl, devVm);
  int code = -1;
  const std::string text = printed(checks, &code);
  INFO(text);
  CHECK(code == 1);
  const StartupCheck& arm_a = check(checks, "bus.arm_a");
  CHECK_FALSE(arm_a.ok);
  CHECK_THAT(arm_a.detail, Contains("= 71.8%") && Contains("2 drive(s)") && Contains("limit 70%"));
  CHECK_THAT(text, Contains("\nbus.arm_a FAIL bus 'arm_a'"));
  CHECK(check(checks, "board").ok);  // the loader cannot know: the load is the schedule's figure
  // ius-sim puts the same traffic on its virtual buses: it refuses the board too.
  CHECK_FALSE(apps::startupChecksPassed(apps::runStartupChecks(dir, ProcessKind::kSim)));
}

TEST_CASE("startup checks: a drive bus with fd true fails naming the bus", "[startup][bus]") {
  const auto dir = test::simBoardVariant(
      "bus_fd", {{"interface: ius-arm-a, bitrate: 1000000}",
                  "interface: ius-arm-a, bitrate: 1000000, fd: true, data_bitrate: 5000000}"}});
  const auto checks = apps::runStartupChecks(dir, ProcessKind::kControl, devVm);
  const std::string text = printed(checks);
  INFO(text);
  CHECK(check(checks, "board").ok);
  CHECK_FALSE(check(checks, "bus").ok);
  CHECK_THAT(check(checks, "bus").detail,
             Contains("bus 'arm_a': fd = true") && Contains("classic CiA 301"));
}

TEST_CASE("startup checks: a bad board prints the loader's message", "[startup]") {
  const auto dir =
      test::simBoardVariant("startup_torque", {{"torque_max: [87, 87,", "torque_max: [870, 87,"}});
  std::string loader_message;
  try {
    board::loadBoard(dir);
  } catch (const board::BoardError& error) {
    loader_message = error.what();
  }
  REQUIRE_FALSE(loader_message.empty());
  for (const ProcessKind kind :
       {ProcessKind::kControl, ProcessKind::kSim, ProcessKind::kPerception}) {
    const auto checks = apps::runStartupChecks(dir, kind, devVm);
    int code = -1;
    const std::string text = printed(checks, &code);
    CHECK(code == 1);
    CHECK(text == "board FAIL " + loader_message + "\nstartup checks: 0 ok, 0 WARN, 1 FAIL\n");
  }
}

TEST_CASE("startup checks: a cyclic URDF fails and names the joint", "[startup][urdf]") {
  // A joint from the flange back to panda_link7, its ancestor: urdfdom accepts it (panda_link7's
  // parent is silently replaced), the walk up from the flange used to loop and grow memory.
  const auto dir = test::simBoardVariant(
      "startup_cycle", {},
      {{"  <link name=\"panda_link8\"/>",
        "  <link name=\"panda_link8\"/>\n  <joint name=\"flange_back\" type=\"fixed\">\n"
        "    <parent link=\"panda_link8\"/><child link=\"panda_link7\"/>\n  </joint>"}});
  const auto checks = apps::runStartupChecks(dir, ProcessKind::kSim, devVm);
  int code = -1;
  const std::string text = printed(checks, &code);
  INFO(text);
  CHECK(code == 1);
  CHECK_FALSE(check(checks, "board").ok);
  CHECK_THAT(check(checks, "board").detail, Contains("link 'panda_link7' has two parent joints") &&
                                                Contains("'panda_joint7'") &&
                                                Contains("'flange_back'"));
}

TEST_CASE("startup checks: an rt_cpu this machine lacks fails, with the CPUs it has",
          "[startup][rt_cpu]") {
  const apps::HostFacts vm = devVm(3, 80);
  const StartupCheck missing = apps::checkRtCpu(3, vm);
  CHECK_FALSE(missing.ok);
  CHECK(missing.detail == "rt_cpu 3 is not a CPU of this machine (online CPUs 0-1)");
  apps::HostFacts pinned = vm;
  pinned.allowed_cpus = std::vector<int>{0};
  CHECK_FALSE(apps::checkRtCpu(1, pinned).ok);
  CHECK_THAT(apps::checkRtCpu(1, pinned).detail,
             Contains("outside this process's CPU affinity (0)"));
  CHECK(apps::checkRtCpu(1, vm).ok);

  // The sim board with a far rt_cpu loads (the loader does not read the host) but cannot start.
  const auto dir = test::simBoardVariant("startup_rt_cpu", {{"rt_cpu: 1", "rt_cpu: 64"}});
  const auto checks = apps::runStartupChecks(dir, ProcessKind::kControl, devVm);
  CHECK(check(checks, "board").ok);
  CHECK_FALSE(check(checks, "rt_cpu").ok);
  CHECK_FALSE(apps::startupChecksPassed(checks));
  // Only the RT process needs the CPU.
  CHECK(apps::startupChecksPassed(apps::runStartupChecks(dir, ProcessKind::kSim, devVm)));
}

TEST_CASE("startup checks: a hardware board needs the RT capabilities, tuning only warns",
          "[startup][rt]") {
  const std::string rtbox = IUS_BOARDS_DIR "/rtbox";
  const auto on_vm = apps::runStartupChecks(rtbox, ProcessKind::kControl, devVm);
  INFO(printed(on_vm));
  CHECK_FALSE(apps::startupChecksPassed(on_vm));
  CHECK_FALSE(check(on_vm, "rt_cpu").ok);  // rt_cpu 3 on a two-CPU machine
  for (const char* required : {"rt.preempt_rt", "rt.isolated_cpus", "rt.memlock", "rt.rtprio"}) {
    INFO(required);
    CHECK_FALSE(check(on_vm, required).ok);
    CHECK_THAT(check(on_vm, required).detail, Contains("drives hardware"));
  }
  for (const char* tuning :
       {"rt.nohz_full", "rt.rcu_nocbs", "rt.irqaffinity", "rt.cpu_governor", "rt.smt"}) {
    INFO(tuning);
    CHECK(check(on_vm, tuning).ok);
    CHECK(check(on_vm, tuning).warning);
  }

  const auto on_box = apps::runStartupChecks(rtbox, ProcessKind::kControl, tunedRtBox);
  INFO(printed(on_box));
  CHECK(apps::startupChecksPassed(on_box));
  for (const auto& c : on_box) CHECK_FALSE(c.warning);
}

TEST_CASE("startup checks: a URDF the model builder refuses fails the model check",
          "[startup][model]") {
  // A prismatic joint is a moving joint to the loader (it has a drive), but the 7-DoF model
  // is revolute only: the board loads, the model check fails with the builder's reason.
  const auto dir = test::simBoardVariant(
      "startup_prismatic", {},
      {{"name=\"panda_joint3\" type=\"revolute\"", "name=\"panda_joint3\" type=\"prismatic\""}});
  const auto checks = apps::runStartupChecks(dir, ProcessKind::kPerception, devVm);
  INFO(printed(checks));
  CHECK(check(checks, "board").ok);
  CHECK_FALSE(check(checks, "model").ok);
  CHECK_THAT(check(checks, "model").detail, Contains("panda_joint3"));
  CHECK_FALSE(apps::startupChecksPassed(checks));
}
