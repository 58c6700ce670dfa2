#include <sched.h>

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "control/runtime/rt_check.hpp"

using ius::runtime::isolcpusList;
using ius::runtime::kernelParameter;
using ius::runtime::parseCpuList;

namespace {

const ius::runtime::RtCheckItem& item(const std::vector<ius::runtime::RtCheckItem>& items,
                                      const std::string& name) {
  for (const auto& i : items) {
    if (i.name == name) return i;
  }
  FAIL("no item " << name);
  return items.front();
}

}  // namespace

TEST_CASE("rt check: CPU lists as the kernel prints them", "[runtime][rt_check]") {
  CHECK(parseCpuList("0-2,5,7-8\n") == std::vector<int>{0, 1, 2, 5, 7, 8});
  CHECK(parseCpuList("3") == std::vector<int>{3});
  CHECK(parseCpuList("\n") == std::vector<int>{});
  CHECK_FALSE(parseCpuList("2-").has_value());
  CHECK_FALSE(parseCpuList("a").has_value());
  CHECK_FALSE(parseCpuList("5-3").has_value());
}

TEST_CASE("rt check: kernel command line parameters", "[runtime][rt_check]") {
  const std::string cmdline =
      "BOOT_IMAGE=/vmlinuz-6.1.0-rt ro quiet isolcpus=domain,managed_irq,2-3 nohz_full=2-3 "
      "rcu_nocbs=2-3 irqaffinity=0-1 threadirqs -- init=arg isolcpus=9\n";
  CHECK(kernelParameter(cmdline, "isolcpus") == "domain,managed_irq,2-3");
  CHECK(kernelParameter(cmdline, "nohz_full") == "2-3");
  CHECK(kernelParameter(cmdline, "threadirqs") == "");
  CHECK_FALSE(kernelParameter(cmdline, "nosmt").has_value());
  CHECK(isolcpusList("domain,managed_irq,2-3") == std::vector<int>{2, 3});
  CHECK(isolcpusList("1,3") == std::vector<int>{1, 3});
  CHECK(isolcpusList("nohz") == std::vector<int>{});
}

TEST_CASE("rt check: PREEMPT_RT detection", "[runtime][rt_check]") {
  CHECK(ius::runtime::isPreemptRt("#1 SMP PREEMPT_RT Debian 6.1.76-1 (2024-02-01)", std::nullopt));
  CHECK(ius::runtime::isPreemptRt("#1 SMP PREEMPT_DYNAMIC", std::string("1\n")));
  CHECK_FALSE(ius::runtime::isPreemptRt("#1 SMP PREEMPT_DYNAMIC @0", std::nullopt));
  CHECK_FALSE(ius::runtime::isPreemptRt("#1 SMP PREEMPT_DYNAMIC", std::string("0\n")));
}

TEST_CASE("rt check: a tuned RT box passes every item", "[runtime][rt_check]") {
  ius::runtime::RtCheckInputs in;
  in.rt_cpu = 3;
  in.rt_priority = 80;
  in.uname_version = "#1 SMP PREEMPT_RT Debian 6.1.76-1";
  in.sys_realtime = "1\n";
  in.isolated = "2-3\n";
  in.nohz_full = "2-3\n";
  in.cmdline = "ro isolcpus=2-3 nohz_full=2-3 rcu_nocbs=2-3 irqaffinity=0-1";
  in.governor = "performance\n";
  in.smt_active = "0\n";
  in.memlock_bytes = ius::runtime::kUnlimited;
  in.rtprio = 95;
  const auto items = ius::runtime::evaluateRtCheck(in);
  CHECK(items.size() == 9);
  for (const auto& i : items) {
    INFO(i.name << ": " << i.value);
    CHECK(i.ok);
  }
  CHECK_THAT(ius::runtime::formatRtCheck(items), Catch::EndsWith("summary 9 ok, 0 WARN\n"));
}

TEST_CASE("rt check: a development VM warns with the fix for each item", "[runtime][rt_check]") {
  ius::runtime::RtCheckInputs in;
  in.rt_cpu = 1;
  in.rt_priority = 80;
  in.uname_version = "#1 SMP PREEMPT_DYNAMIC @0";
  in.isolated = "\n";
  in.nohz_full = "(null)\n";
  in.cmdline = "console=ttyS0 quiet -- --firecracker-init";
  in.smt_active = "1\n";
  in.memlock_bytes = 8192 * 1024;
  in.rtprio = 0;
  const auto items = ius::runtime::evaluateRtCheck(in);
  for (const auto& i : items) CHECK_FALSE(i.ok);
  CHECK(item(items, "isolated_cpus").advice == "isolcpus=1 on the kernel command line");
  CHECK(item(items, "nohz_full").advice == "nohz_full=1 on the kernel command line");
  CHECK(item(items, "memlock").value == "RLIMIT_MEMLOCK 8192 KiB");
  CHECK(item(items, "rtprio").value == "RLIMIT_RTPRIO 0 (rt_priority 80)");
  CHECK(item(items, "rtprio").advice == "LimitRTPRIO=80 (systemd) or rtprio in limits.conf");
  CHECK(item(items, "cpu_governor").value == "no cpufreq (cpu1)");
  CHECK(item(items, "smt").value == "active = 1");
  // An irqaffinity that includes the RT CPU does not count.
  in.cmdline = "irqaffinity=0-1";
  CHECK_FALSE(item(ius::runtime::evaluateRtCheck(in), "irqaffinity").ok);
  // Root is not bound by the rlimits.
  in.privileged = true;
  CHECK(item(ius::runtime::evaluateRtCheck(in), "rtprio").ok);
  CHECK_THAT(ius::runtime::formatRtCheck(items), Catch::Contains("summary 0 ok, 9 WARN"));
}

TEST_CASE("rt check: a refused SCHED_FIFO request fails rtprio even for root",
          "[runtime][rt_check]") {
  ius::runtime::RtCheckInputs in;
  in.rt_priority = 80;
  in.rtprio = ius::runtime::kUnlimited;
  in.privileged = true;  // root in a container without CAP_SYS_NICE
  in.sched_fifo_refusal = "Operation not permitted";
  const auto refused = item(ius::runtime::evaluateRtCheck(in), "rtprio");
  CHECK_FALSE(refused.ok);
  CHECK_THAT(refused.value, Catch::Contains("SCHED_FIFO refused: Operation not permitted"));
  in.sched_fifo_refusal = "";
  const auto granted = item(ius::runtime::evaluateRtCheck(in), "rtprio");
  CHECK(granted.ok);
  CHECK_THAT(granted.value, Catch::Contains("SCHED_FIFO granted"));
}

TEST_CASE("rt check: the items without which latency has no bound are marked",
          "[runtime][rt_check]") {
  const auto items = ius::runtime::evaluateRtCheck(ius::runtime::RtCheckInputs{});
  for (const char* name : {"preempt_rt", "isolated_cpus", "memlock", "rtprio"}) {
    INFO(name);
    CHECK(item(items, name).bounds_latency);
  }
  for (const char* name : {"nohz_full", "rcu_nocbs", "irqaffinity", "cpu_governor", "smt"}) {
    INFO(name);
    CHECK_FALSE(item(items, name).bounds_latency);
  }
}

TEST_CASE("rt check: the SCHED_FIFO probe leaves the calling thread's policy alone",
          "[runtime][rt_check]") {
  const int before = sched_getscheduler(0);
  const std::string refusal = ius::runtime::probeSchedFifo(1);
  INFO("probe: '" << refusal << "'");
  CHECK(sched_getscheduler(0) == before);
}
