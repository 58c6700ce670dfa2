#include "control/runtime/rt_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace ius::runtime {
namespace {

// Touches `bytes` of stack below the caller so those pages are resident (and locked) before
// the RT loop needs them.
[[gnu::noinline]] void prefaultStack(std::size_t bytes) {
  constexpr std::size_t kChunk = 64u << 10;
  volatile unsigned char buffer[kChunk];
  for (std::size_t i = 0; i < kChunk; i += 4096) buffer[i] = 0;
  if (bytes > kChunk) prefaultStack(bytes - kChunk);
  buffer[0] = buffer[kChunk - 1];
}

std::string errorText(int error) {
  return std::strerror(error);
}

}  // namespace

std::string lockProcessMemory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return {};
  const int error = errno;
  return "mlockall(MCL_CURRENT|MCL_FUTURE) failed: " + errorText(error) +
         " (raise RLIMIT_MEMLOCK, e.g. LimitMEMLOCK=infinity); page faults may delay the RT loop";
}

RtThread::RtThread(const RtThreadConfig& config, std::function<void()> body)
    : config_(config), body_(std::move(body)) {
  pthread_attr_t attributes;
  pthread_attr_init(&attributes);
  if (pthread_attr_setstacksize(&attributes, config_.stack_bytes) != 0) {
    report_.warnings.push_back("stack size " + std::to_string(config_.stack_bytes) +
                               " refused; using the default");
  }
  pthread_t thread;
  const int created = pthread_create(&thread, &attributes, &RtThread::entry, this);
  pthread_attr_destroy(&attributes);
  if (created != 0) throw std::runtime_error("pthread_create failed: " + errorText(created));
  handle_ = static_cast<unsigned long>(thread);
  joinable_ = true;
  while (!setup_done_.load(std::memory_order_acquire)) std::this_thread::yield();
}

RtThread::~RtThread() {
  join();
}

void RtThread::join() {
  if (!joinable_) return;
  pthread_join(static_cast<pthread_t>(handle_), nullptr);
  joinable_ = false;
}

void* RtThread::entry(void* self) {
  static_cast<RtThread*>(self)->run();
  return nullptr;
}

void RtThread::run() {
  const pthread_t self = pthread_self();
  pthread_setname_np(self, config_.name.substr(0, 15).c_str());
  if (config_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (config_.cpu < CPU_SETSIZE) CPU_SET(config_.cpu, &set);
    const int error = pthread_setaffinity_np(self, sizeof(set), &set);
    if (error == 0) {
      report_.affinity_applied = true;
    } else {
      report_.warnings.push_back("CPU affinity to rt_cpu " + std::to_string(config_.cpu) +
                                 " failed: " + errorText(error) +
                                 "; the RT thread runs on any CPU");
    }
  }
  if (config_.priority > 0) {
    sched_param parameters{};
    parameters.sched_priority = config_.priority;
    const int error = pthread_setschedparam(self, SCHED_FIFO, &parameters);
    if (error == 0) {
      report_.fifo_applied = true;
    } else {
      report_.warnings.push_back("SCHED_FIFO priority " + std::to_string(config_.priority) +
                                 " failed: " + errorText(error) +
                                 " (needs CAP_SYS_NICE or LimitRTPRIO); running SCHED_OTHER");
    }
  }
  prefaultStack(config_.prefault_bytes);
  report_.stack_prefaulted = true;
  setup_done_.store(true, std::memory_order_release);
  body_();
}

void printRtWarnings(const RtSetupReport& report) {
  for (const auto& warning : report.warnings)
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
}

}  // namespace ius::runtime
