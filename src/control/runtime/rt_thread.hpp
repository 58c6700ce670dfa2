#pragma once
// Start-up of the RT thread: SCHED_FIFO at the board's priority, pinned to the board's CPU,
// with its stack prefaulted, after the process memory was locked. Each step that the system
// refuses (no CAP_SYS_NICE, RLIMIT_RTPRIO 0, CPU not present, RLIMIT_MEMLOCK too small) is
// degraded to a clear warning rather than a failure, so development machines still run; the
// report says what was and was not applied, and --check says why.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace ius::runtime {

struct RtThreadConfig {
  std::string name = "ius-rt";  // thread name (15 chars max, as the kernel keeps it)
  int cpu = -1;                 // -1: no affinity
  int priority = 0;             // 1..99: SCHED_FIFO; 0: stay SCHED_OTHER
  std::size_t stack_bytes = 8u << 20;
  std::size_t prefault_bytes = 512u << 10;  // touched at start so the RT path never page-faults
};

struct RtSetupReport {
  bool fifo_applied = false;
  bool affinity_applied = false;
  bool stack_prefaulted = false;
  std::vector<std::string> warnings;  // one sentence each, naming the setting and errno's text
};

// mlockall(MCL_CURRENT | MCL_FUTURE). Returns an empty string or a warning.
std::string lockProcessMemory();

// Runs `body` on a new thread configured as above. The constructor returns once the thread has
// applied (or failed to apply) its settings, so report() is complete.
class RtThread {
 public:
  RtThread(const RtThreadConfig& config, std::function<void()> body);
  ~RtThread();  // joins
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;

  void join();
  const RtSetupReport& report() const { return report_; }

 private:
  static void* entry(void* self);
  void run();

  RtThreadConfig config_;
  std::function<void()> body_;
  RtSetupReport report_;
  std::atomic<bool> setup_done_{false};
  unsigned long handle_ = 0;  // pthread_t
  bool joinable_ = false;
};

// Prints each warning of `report` to stderr with a "warning: " prefix.
void printRtWarnings(const RtSetupReport& report);

}  // namespace ius::runtime
