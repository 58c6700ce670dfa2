#pragma once
// Proves which system calls a thread makes: installs a seccomp filter on the calling thread only
// (no TSYNC) that lets an allow-list through and traps every other call into a SIGSYS handler,
// which records the call's number and makes it fail with ENOSYS. Used on the RT thread of a test
// to show that its cycle makes no system call beyond sleeping on its clock and the non-blocking
// CAN I/O. The filter cannot be removed: the thread must not end through calls outside the
// allow-list (park it with parkForever()). Linux x86-64 only.
#include <cstddef>
#include <initializer_list>

namespace ius::testing {

class SyscallGuard {
 public:
  static constexpr int kMaxRecorded = 64;

  // Installs the filter on this thread, allowing exactly `allowed` (syscall numbers) plus
  // rt_sigreturn, exit and exit_group. Returns false (with errno) if the kernel refused.
  static bool install(std::initializer_list<long> allowed);
  // Trapped (refused) calls so far, on any guarded thread, and the first kMaxRecorded numbers.
  static std::size_t trapped();
  static long trappedNumber(int i);
  // Sleeps forever on clock_nanosleep (allowed by every filter here): a guarded thread's end.
  [[noreturn]] static void parkForever();
};

}  // namespace ius::testing
