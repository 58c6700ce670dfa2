#include "support/syscall_guard.hpp"

#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <time.h>
#include <ucontext.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <vector>

namespace ius::testing {
namespace {

std::atomic<std::size_t> g_trapped{0};
std::atomic<long> g_numbers[SyscallGuard::kMaxRecorded];

void onSigsys(int, siginfo_t* info, void* context) {
  const std::size_t n = g_trapped.fetch_add(1);
  if (n < SyscallGuard::kMaxRecorded) g_numbers[n].store(info->si_syscall);
  // The trapped call returns -ENOSYS to its caller.
  auto* uc = static_cast<ucontext_t*>(context);
  uc->uc_mcontext.gregs[REG_RAX] = -ENOSYS;
}

}  // namespace

bool SyscallGuard::install(std::initializer_list<long> allowed) {
  struct sigaction action {};
  action.sa_sigaction = onSigsys;
  action.sa_flags = SA_SIGINFO;
  sigemptyset(&action.sa_mask);
  if (sigaction(SIGSYS, &action, nullptr) != 0) return false;

  std::vector<long> numbers(allowed);
  numbers.push_back(SYS_rt_sigreturn);
  numbers.push_back(SYS_exit);
  numbers.push_back(SYS_exit_group);
  std::vector<sock_filter> program;
  // Any other architecture: kill (the numbers below are x86-64's).
  program.push_back(BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch)));
  program.push_back(BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, AUDIT_ARCH_X86_64, 1, 0));
  program.push_back(BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_KILL_PROCESS));
  program.push_back(BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)));
  for (const long nr : numbers) {
    program.push_back(BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, static_cast<__u32>(nr), 0, 1));
    program.push_back(BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW));
  }
  program.push_back(BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_TRAP));
  sock_fprog fprog{static_cast<unsigned short>(program.size()), program.data()};
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) return false;
  return prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &fprog) == 0;
}

std::size_t SyscallGuard::trapped() {
  return g_trapped.load();
}

long SyscallGuard::trappedNumber(int i) {
  return g_numbers[i].load();
}

void SyscallGuard::parkForever() {
  for (;;) {
    timespec pause{3600, 0};
    ::syscall(SYS_clock_nanosleep, CLOCK_MONOTONIC, 0, &pause, nullptr);
  }
}

}  // namespace ius::testing
