#pragma once
// The start-up checks every process runs before it does anything (and prints with `--check`):
// each is one line "<name> ok|WARN|FAIL <detail>"; any FAIL means the process must not start.
//
//   board        the board loads and validates (the loader's one-line error when it does not)
//   model        the URDF model builds and its joints are the board's drives, in order
//   bus.<name>   per bus, the worst-case load at control.rate_hz under the 70% limit, with the
//                figures (control and sim: both put that traffic on the bus)
//   rt_cpu       control.rt_cpu is an online CPU of this machine that this process may use
//                (control only). It is here and not in the loader: the board describes its target
//                machine and loads on any machine (tests, CI, a laptop); whether this machine has
//                that CPU is a fact of the host the process starts on.
//   rt.<item>    the RT capabilities of runtime::evaluateRtCheck (control only). On a simulated
//                board every missing item is a WARN: the loop runs in lockstep with ius-sim's
//                clock, so host latency delays the simulation, never the arm. On a board that
//                drives hardware, an item without which the cycle time has no bound (PREEMPT_RT,
//                rt_cpu isolated, locked memory, SCHED_FIFO at rt_priority) is a FAIL; the tuning
//                items (nohz_full, rcu_nocbs, irqaffinity, governor, SMT) stay WARNs.
//
// Checks after a failed `board` are not run (they need the board). Start-up only: allocates.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "control/runtime/rt_check.hpp"

namespace ius::apps {

enum class ProcessKind { kControl, kSim, kPerception };

struct StartupCheck {
  std::string name;
  bool ok = false;       // false: FAIL, the process must not start
  bool warning = false;  // ok but worth reading: WARN
  std::string detail;
};

// What the host-dependent checks read from the machine; tests give their own.
struct HostFacts {
  std::optional<std::vector<int>> online_cpus;   // /sys/devices/system/cpu/online
  std::optional<std::vector<int>> allowed_cpus;  // this process's affinity mask
  runtime::RtCheckInputs rt;
};
using HostFactsReader = std::function<HostFacts(int rt_cpu, int rt_priority)>;
HostFacts readHostFacts(int rt_cpu, int rt_priority);  // this machine

std::vector<StartupCheck> runStartupChecks(const std::filesystem::path& board_dir, ProcessKind kind,
                                           const HostFactsReader& read_host = readHostFacts);

// The rt_cpu line alone (pure).
StartupCheck checkRtCpu(int rt_cpu, const HostFacts& host);

bool startupChecksPassed(const std::vector<StartupCheck>& checks);
// One line per check, then "startup checks: N ok, M WARN, K FAIL". Returns the exit code: 0 when
// no check failed, else 1.
int printStartupChecks(const std::vector<StartupCheck>& checks, FILE* out);

}  // namespace ius::apps
