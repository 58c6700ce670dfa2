#include "apps/checks/startup_checks.hpp"

#include <sched.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"
#include "drivers/canopen/bus_schedule.hpp"

namespace ius::apps {

namespace {

StartupCheck pass(std::string name, std::string detail) {
  return {std::move(name), true, false, std::move(detail)};
}
StartupCheck warn(std::string name, std::string detail) {
  return {std::move(name), true, true, std::move(detail)};
}
StartupCheck fail(std::string name, std::string detail) {
  return {std::move(name), false, false, std::move(detail)};
}

std::string cpuListText(const std::vector<int>& cpus) {
  std::string text;
  for (std::size_t i = 0; i < cpus.size();) {
    std::size_t last = i;
    while (last + 1 < cpus.size() && cpus[last + 1] == cpus[last] + 1) ++last;
    text += (text.empty() ? "" : ",") + std::to_string(cpus[i]) +
            (last > i ? "-" + std::to_string(cpus[last]) : "");
    i = last + 1;
  }
  return text.empty() ? "none" : text;
}

bool contains(const std::vector<int>& cpus, int cpu) {
  return std::find(cpus.begin(), cpus.end(), cpu) != cpus.end();
}

StartupCheck checkModel(const board::Board& board) {
  try {
    const model::Model model = model::buildModel(board);
    for (std::size_t i = 0; i < board.drives.size(); ++i) {
      const std::string joint(model.joint_names[i].data());
      if (joint != board.drives[i].joint) {
        return fail("model", "joint " + std::to_string(i + 1) + " of the model is '" + joint +
                                 "', drives[" + std::to_string(i) + "] names '" +
                                 board.drives[i].joint + "'");
      }
    }
    return pass("model", std::to_string(model::kDof) + " joints '" + board.robot.base_link +
                             "' to '" + board.robot.flange_link + "' in " +
                             board.robot.urdf.filename().string() + ", as the drives list them");
  } catch (const std::exception& error) {
    return fail("model", error.what());
  }
}

void checkBuses(const board::Board& board, std::vector<StartupCheck>& checks) {
  const canopen::ScheduleOptions options;
  canopen::BusSchedule schedule;
  try {
    schedule = canopen::computeBusSchedule(board, options);
  } catch (const std::exception& error) {
    checks.push_back(fail("bus", error.what()));
    return;
  }
  char limit[32];
  std::snprintf(limit, sizeof limit, "%.0f%%", options.load_limit_pct);
  for (const auto& traffic : schedule.buses) {
    const std::string detail = traffic.describe() + ", limit " + limit;
    checks.push_back(traffic.load_pct > options.load_limit_pct
                         ? fail("bus." + traffic.bus, detail)
                         : pass("bus." + traffic.bus, detail));
  }
}

void checkRt(const board::Board& board, const HostFacts& host, std::vector<StartupCheck>& checks) {
  for (const auto& item : runtime::evaluateRtCheck(host.rt)) {
    const std::string name = "rt." + item.name;
    if (item.ok) {
      checks.push_back(pass(name, item.value));
      continue;
    }
    const std::string detail = item.value + " -- " + item.advice;
    if (item.bounds_latency && !board.simulated) {
      checks.push_back(
          fail(name, detail + " (required: board '" + board.name + "' drives hardware)"));
    } else {
      checks.push_back(warn(name, detail));
    }
  }
}

std::optional<std::vector<int>> readOnlineCpus() {
  std::ifstream file("/sys/devices/system/cpu/online");
  if (!file) return std::nullopt;
  std::stringstream text;
  text << file.rdbuf();
  return runtime::parseCpuList(text.str());
}

std::optional<std::vector<int>> readAllowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return std::nullopt;
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
  }
  return cpus;
}

}  // namespace

HostFacts readHostFacts(int rt_cpu, int rt_priority) {
  HostFacts host;
  host.online_cpus = readOnlineCpus();
  host.allowed_cpus = readAllowedCpus();
  host.rt = runtime::readRtCheckInputs(rt_cpu, rt_priority);
  return host;
}

StartupCheck checkRtCpu(int rt_cpu, const HostFacts& host) {
  const std::string cpu = "rt_cpu " + std::to_string(rt_cpu);
  if (!host.online_cpus) return fail("rt_cpu", cpu + ": the online CPUs cannot be read");
  const std::string online = "online CPUs " + cpuListText(*host.online_cpus);
  if (!contains(*host.online_cpus, rt_cpu)) {
    return fail("rt_cpu", cpu + " is not a CPU of this machine (" + online + ")");
  }
  if (host.allowed_cpus && !contains(*host.allowed_cpus, rt_cpu)) {
    return fail("rt_cpu", cpu + " is online but outside this process's CPU affinity (" +
                              cpuListText(*host.allowed_cpus) + ")");
  }
  return pass("rt_cpu", cpu + " (" + online + ")");
}

std::vector<StartupCheck> runStartupChecks(const std::filesystem::path& board_dir, ProcessKind kind,
                                           const HostFactsReader& read_host) {
  std::vector<StartupCheck> checks;
  board::Board board;
  try {
    board = board::loadBoard(board_dir);
  } catch (const std::exception& error) {
    checks.push_back(fail("board", error.what()));
    return checks;  // every other check reads the board
  }
  checks.push_back(pass("board", (board.directory / "board.yaml").string() + ": '" + board.name +
                                     "', " + (board.simulated ? "simulated" : "hardware")));
  checks.push_back(checkModel(board));
  if (kind == ProcessKind::kControl || kind == ProcessKind::kSim) checkBuses(board, checks);
  if (kind == ProcessKind::kControl) {
    const HostFacts host = read_host(board.control.rt_cpu, board.control.rt_priority);
    checks.push_back(checkRtCpu(board.control.rt_cpu, host));
    checkRt(board, host, checks);
  }
  return checks;
}

bool startupChecksPassed(const std::vector<StartupCheck>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const auto& check) { return check.ok; });
}

int printStartupChecks(const std::vector<StartupCheck>& checks, FILE* out) {
  int ok = 0, warnings = 0, failures = 0;
  for (const auto& check : checks) {
    const char* status = !check.ok ? "FAIL" : check.warning ? "WARN" : "ok";
    (!check.ok ? failures : check.warning ? warnings : ok) += 1;
    std::fprintf(out, "%s %s %s\n", check.name.c_str(), status, check.detail.c_str());
  }
  std::fprintf(out, "startup checks: %d ok, %d WARN, %d FAIL\n", ok, warnings, failures);
  std::fflush(out);
  return failures == 0 ? 0 : 1;
}

}  // namespace ius::apps
