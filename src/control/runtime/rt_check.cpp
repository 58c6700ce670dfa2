#include "control/runtime/rt_check.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

namespace ius::runtime {
namespace {

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
    text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    text.remove_suffix(1);
  return text;
}

std::optional<int> parseInt(std::string_view text) {
  int value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size() || value < 0) {
    return std::nullopt;
  }
  return value;
}

std::optional<std::string> readFile(const char* path) {
  std::ifstream file(path);
  if (!file) return std::nullopt;
  std::stringstream content;
  content << file.rdbuf();
  return content.str();
}

bool contains(const std::optional<std::vector<int>>& cpus, int cpu) {
  return cpus && std::find(cpus->begin(), cpus->end(), cpu) != cpus->end();
}

std::string bytesText(std::uint64_t bytes) {
  if (bytes == kUnlimited) return "unlimited";
  return std::to_string(bytes / 1024) + " KiB";
}

}  // namespace

std::optional<std::vector<int>> parseCpuList(std::string_view text) {
  text = trim(text);
  std::vector<int> cpus;
  while (!text.empty()) {
    const std::size_t comma = text.find(',');
    const std::string_view item = trim(text.substr(0, comma));
    text = comma == std::string_view::npos ? std::string_view() : text.substr(comma + 1);
    const std::size_t dash = item.find('-');
    if (dash == std::string_view::npos) {
      const auto cpu = parseInt(item);
      if (!cpu) return std::nullopt;
      cpus.push_back(*cpu);
    } else {
      const auto first = parseInt(item.substr(0, dash));
      const auto last = parseInt(item.substr(dash + 1));
      if (!first || !last || *last < *first || *last - *first > 4096) return std::nullopt;
      for (int cpu = *first; cpu <= *last; ++cpu) cpus.push_back(cpu);
    }
  }
  return cpus;
}

std::optional<std::string> kernelParameter(std::string_view cmdline, std::string_view key) {
  std::optional<std::string> found;
  std::size_t i = 0;
  while (i < cmdline.size()) {
    while (i < cmdline.size() && std::isspace(static_cast<unsigned char>(cmdline[i]))) ++i;
    const std::size_t start = i;
    while (i < cmdline.size() && !std::isspace(static_cast<unsigned char>(cmdline[i]))) ++i;
    const std::string_view word = cmdline.substr(start, i - start);
    if (word == "--") break;  // the rest belongs to init
    const std::size_t equals = word.find('=');
    const std::string_view name = word.substr(0, equals);
    if (name == key) {
      // The last occurrence wins, as in the kernel.
      found =
          equals == std::string_view::npos ? std::string() : std::string(word.substr(equals + 1));
    }
  }
  return found;
}

std::optional<std::vector<int>> isolcpusList(std::string_view value) {
  // isolcpus=[flag,...,]<cpu-list>: flags are words, the list starts at the first digit.
  std::size_t start = 0;
  while (start < value.size()) {
    const std::size_t comma = value.find(',', start);
    const std::string_view item = value.substr(start, comma - start);
    if (!item.empty() && std::isdigit(static_cast<unsigned char>(item[0]))) break;
    if (comma == std::string_view::npos) return std::vector<int>{};
    start = comma + 1;
  }
  return parseCpuList(value.substr(std::min(start, value.size())));
}

bool isPreemptRt(std::string_view uname_version, const std::optional<std::string>& sys_realtime) {
  if (sys_realtime && trim(*sys_realtime) == "1") return true;
  return uname_version.find("PREEMPT_RT") != std::string_view::npos;
}

std::vector<RtCheckItem> evaluateRtCheck(const RtCheckInputs& in) {
  std::vector<RtCheckItem> items;
  const std::string cpu = std::to_string(in.rt_cpu);

  {
    RtCheckItem item{"preempt_rt", isPreemptRt(in.uname_version, in.sys_realtime), "", ""};
    item.value = "uname -v '" + std::string(trim(in.uname_version)) + "', /sys/kernel/realtime " +
                 (in.sys_realtime ? "'" + std::string(trim(*in.sys_realtime)) + "'" : "absent");
    if (!item.ok) item.advice = "boot a PREEMPT_RT kernel (Debian: linux-image-rt-amd64)";
    item.bounds_latency = true;
    items.push_back(item);
  }
  {
    std::optional<std::vector<int>> isolated;
    if (in.isolated) isolated = parseCpuList(*in.isolated);
    if (!isolated || isolated->empty()) {
      if (auto parameter = kernelParameter(in.cmdline, "isolcpus"))
        isolated = isolcpusList(*parameter);
    }
    RtCheckItem item{"isolated_cpus", contains(isolated, in.rt_cpu), "", ""};
    item.value =
        "'" + std::string(in.isolated ? trim(*in.isolated) : "absent") + "' (rt_cpu " + cpu + ")";
    if (!item.ok) item.advice = "isolcpus=" + cpu + " on the kernel command line";
    item.bounds_latency = true;
    items.push_back(item);
  }
  {
    std::optional<std::vector<int>> nohz;
    if (in.nohz_full && !trim(*in.nohz_full).empty() && trim(*in.nohz_full) != "(null)") {
      nohz = parseCpuList(*in.nohz_full);
    }
    if (!nohz) {
      if (auto parameter = kernelParameter(in.cmdline, "nohz_full"))
        nohz = parseCpuList(*parameter);
    }
    RtCheckItem item{"nohz_full", contains(nohz, in.rt_cpu), "", ""};
    item.value = "'" + std::string(in.nohz_full ? trim(*in.nohz_full) : "absent") + "'";
    if (!item.ok) item.advice = "nohz_full=" + cpu + " on the kernel command line";
    items.push_back(item);
  }
  {
    const auto parameter = kernelParameter(in.cmdline, "rcu_nocbs");
    std::optional<std::vector<int>> list;
    if (parameter) list = parseCpuList(*parameter);
    RtCheckItem item{"rcu_nocbs", contains(list, in.rt_cpu),
                     parameter ? "'" + *parameter + "'" : "absent", ""};
    if (!item.ok) item.advice = "rcu_nocbs=" + cpu + " on the kernel command line";
    items.push_back(item);
  }
  {
    const auto parameter = kernelParameter(in.cmdline, "irqaffinity");
    std::optional<std::vector<int>> list;
    if (parameter) list = parseCpuList(*parameter);
    RtCheckItem item{"irqaffinity", list && !list->empty() && !contains(list, in.rt_cpu),
                     parameter ? "'" + *parameter + "'" : "absent", ""};
    if (!item.ok) item.advice = "irqaffinity=<housekeeping CPUs, not " + cpu + ">";
    items.push_back(item);
  }
  {
    const std::string governor = in.governor ? std::string(trim(*in.governor)) : "";
    RtCheckItem item{
        "cpu_governor", governor == "performance",
        in.governor ? "'" + governor + "' (cpu" + cpu + ")" : "no cpufreq (cpu" + cpu + ")", ""};
    if (!item.ok)
      item.advice = "set the performance governor (cpupower frequency-set -g performance)";
    items.push_back(item);
  }
  {
    const std::string active = in.smt_active ? std::string(trim(*in.smt_active)) : "";
    RtCheckItem item{"smt", in.smt_active && active == "0",
                     in.smt_active ? "active = " + active : "unknown (no smt/active)", ""};
    if (!item.ok) item.advice = "disable SMT (nosmt) or keep rt_cpu's sibling idle";
    items.push_back(item);
  }
  {
    RtCheckItem item{
        "memlock", in.memlock_bytes == kUnlimited || in.privileged,
        "RLIMIT_MEMLOCK " + bytesText(in.memlock_bytes) + (in.privileged ? " (privileged)" : ""),
        ""};
    if (!item.ok)
      item.advice = "LimitMEMLOCK=infinity (systemd) or memlock unlimited (limits.conf)";
    item.bounds_latency = true;
    items.push_back(item);
  }
  {
    const bool enough =
        in.rtprio == kUnlimited || in.rtprio >= static_cast<std::uint64_t>(in.rt_priority);
    RtCheckItem item{
        "rtprio", enough || in.privileged,
        "RLIMIT_RTPRIO " +
            (in.rtprio == kUnlimited ? std::string("unlimited") : std::to_string(in.rtprio)) +
            " (rt_priority " + std::to_string(in.rt_priority) + ")" +
            (in.privileged ? " (privileged)" : ""),
        ""};
    // A real request beats the rlimit arithmetic: root in a container may lack CAP_SYS_NICE.
    if (in.sched_fifo_refusal) {
      item.ok = in.sched_fifo_refusal->empty();
      item.value +=
          item.ok ? ", SCHED_FIFO granted" : ", SCHED_FIFO refused: " + *in.sched_fifo_refusal;
    }
    if (!item.ok)
      item.advice =
          "LimitRTPRIO=" + std::to_string(in.rt_priority) + " (systemd) or rtprio in limits.conf";
    item.bounds_latency = true;
    items.push_back(item);
  }
  return items;
}

std::string probeSchedFifo(int priority) {
  std::string refusal;
  std::thread probe([&refusal, priority] {
    sched_param param{};
    param.sched_priority = priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (error != 0) refusal = std::strerror(error);
  });
  probe.join();
  return refusal;
}

RtCheckInputs readRtCheckInputs(int rt_cpu, int rt_priority) {
  RtCheckInputs in;
  in.rt_cpu = rt_cpu;
  in.rt_priority = rt_priority;
  utsname names{};
  if (uname(&names) == 0) in.uname_version = names.version;
  in.sys_realtime = readFile("/sys/kernel/realtime");
  in.isolated = readFile("/sys/devices/system/cpu/isolated");
  in.nohz_full = readFile("/sys/devices/system/cpu/nohz_full");
  in.cmdline = readFile("/proc/cmdline").value_or("");
  const std::string governor_path =
      "/sys/devices/system/cpu/cpu" + std::to_string(rt_cpu) + "/cpufreq/scaling_governor";
  in.governor = readFile(governor_path.c_str());
  in.smt_active = readFile("/sys/devices/system/cpu/smt/active");
  rlimit limit{};
  if (getrlimit(RLIMIT_MEMLOCK, &limit) == 0) {
    in.memlock_bytes = limit.rlim_cur == RLIM_INFINITY ? kUnlimited : limit.rlim_cur;
  }
  if (getrlimit(RLIMIT_RTPRIO, &limit) == 0) {
    in.rtprio = limit.rlim_cur == RLIM_INFINITY ? kUnlimited : limit.rlim_cur;
  }
  in.privileged = geteuid() == 0;
  in.sched_fifo_refusal = probeSchedFifo(rt_priority);
  return in;
}

std::string formatRtCheck(const std::vector<RtCheckItem>& items) {
  std::string text;
  int warnings = 0;
  for (const auto& item : items) {
    text += item.name + (item.ok ? " ok " : " WARN ") + item.value;
    if (!item.ok) {
      text += " -- " + item.advice;
      ++warnings;
    }
    text += "\n";
  }
  text +=
      "summary " + std::to_string(items.size() - static_cast<std::size_t>(warnings)) + " ok, " +
      std::to_string(warnings) + " WARN" +
      (warnings ? " (latency on this machine is not bounded; see deploy/docs/rt-box.md)\n" : "\n");
  return text;
}

}  // namespace ius::runtime
