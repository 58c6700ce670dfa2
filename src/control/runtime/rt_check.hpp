#pragma once
// The RT part of the start-up checks (`ius-control --check`, apps/checks): what on this
// machine helps or hurts the RT loop. The inputs are the texts of a few kernel files, two rlimits
// and a SCHED_FIFO probe (readRtCheckInputs gathers them); evaluating them is pure, so the
// parsers are tested on sample file contents.
//
// Each item says whether the loop's latency has a bound at all without it (bounds_latency:
// PREEMPT_RT, the isolated rt_cpu, locked memory, SCHED_FIFO at rt_priority) or whether it is
// tuning that narrows the jitter (nohz_full, rcu_nocbs, irqaffinity, governor, SMT). The start-up
// checks fail a non-simulated board on the first kind and warn on the second.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ius::runtime {

// "0-2,5,7-8\n" -> {0,1,2,5,7,8}; "" or "\n" -> {}; nullopt if malformed.
std::optional<std::vector<int>> parseCpuList(std::string_view text);

// The value of `key=` on a kernel command line ("isolcpus=domain,managed_irq,2-3" -> that
// text), "" for a bare flag, nullopt if absent. Stops at " -- " (init's arguments).
std::optional<std::string> kernelParameter(std::string_view cmdline, std::string_view key);

// The CPU list of isolcpus=, skipping its flags (domain, managed_irq, nohz).
std::optional<std::vector<int>> isolcpusList(std::string_view value);

// True for a PREEMPT_RT kernel: /sys/kernel/realtime is "1", or uname -v names PREEMPT_RT.
bool isPreemptRt(std::string_view uname_version, const std::optional<std::string>& sys_realtime);

inline constexpr std::uint64_t kUnlimited = ~0ull;

struct RtCheckInputs {
  int rt_cpu = 0;
  int rt_priority = 80;
  std::string uname_version;                // uname -v
  std::optional<std::string> sys_realtime;  // /sys/kernel/realtime
  std::optional<std::string> isolated;      // /sys/devices/system/cpu/isolated
  std::optional<std::string> nohz_full;     // /sys/devices/system/cpu/nohz_full
  std::string cmdline;                      // /proc/cmdline
  std::optional<std::string> governor;      // cpu<rt_cpu>/cpufreq/scaling_governor
  std::optional<std::string> smt_active;    // /sys/devices/system/cpu/smt/active
  std::uint64_t memlock_bytes = 0;          // RLIMIT_MEMLOCK soft limit (kUnlimited)
  std::uint64_t rtprio = 0;                 // RLIMIT_RTPRIO soft limit
  bool privileged = false;                  // euid 0 / CAP_SYS_NICE: rlimits do not bind
  // The result of really asking for SCHED_FIFO at rt_priority (probeSchedFifo): nullopt when not
  // probed, then the rlimit decides; else "" when granted or the refusal (strerror).
  std::optional<std::string> sched_fifo_refusal;
};

struct RtCheckItem {
  std::string name;  // preempt_rt, isolated_cpus, nohz_full, rcu_nocbs, irqaffinity,
                     // cpu_governor, smt, memlock, rtprio
  bool ok = false;
  std::string value;            // what was found
  std::string advice;           // what to change when !ok
  bool bounds_latency = false;  // without it the cycle time has no bound (see the top)
};

std::vector<RtCheckItem> evaluateRtCheck(const RtCheckInputs& inputs);
// Starts a short-lived thread that asks for SCHED_FIFO at `priority` and ends: "" when granted,
// else the reason. Leaves the calling thread's policy alone.
std::string probeSchedFifo(int priority);
// Reads this machine, including the SCHED_FIFO probe.
RtCheckInputs readRtCheckInputs(int rt_cpu, int rt_priority);
// One line per item: "<name> ok|WARN <value>[ -- <advice>]", then a summary line.
std::string formatRtCheck(const std::vector<RtCheckItem>& items);

}  // namespace ius::runtime
