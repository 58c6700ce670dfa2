#include "drivers/can/shared_clock.hpp"

#include <fcntl.h>
#include <linux/futex.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace ius::can {

namespace {

void checkName(const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos) {
    throw std::runtime_error("shared clock name '" + name +
                             "' is invalid: expected a non-empty name without '/'");
  }
}

double monotonicS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
}  // namespace

std::string SharedClock::shmObjectName(const std::string& name) {
  return "/ius_clock_" + name;
}

SharedClock::SharedClock(const std::string& name, std::int64_t start_ns) : name_(name) {
  checkName(name);
  bool created = true;
  int fd = shm_open(shmObjectName(name).c_str(), O_RDWR | O_CREAT | O_EXCL, 0660);
  if (fd < 0 && errno == EEXIST) {
    created = false;
    fd = shm_open(shmObjectName(name).c_str(), O_RDWR, 0660);
  }
  if (fd < 0)
    throw std::runtime_error("shared clock '" + name +
                             "': shm_open failed: " + std::strerror(errno));
  if (created && ftruncate(fd, sizeof(Segment)) != 0) {
    close(fd);
    throw std::runtime_error("shared clock '" + name +
                             "': ftruncate failed: " + std::strerror(errno));
  }
  for (int i = 0; !created && i < 1000; ++i) {
    struct stat st {};
    if (fstat(fd, &st) == 0 && st.st_size >= static_cast<off_t>(sizeof(Segment))) break;
    usleep(1000);
  }
  void* mem = mmap(nullptr, sizeof(Segment), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (mem == MAP_FAILED)
    throw std::runtime_error("shared clock '" + name + "': mmap failed: " + std::strerror(errno));
  segment_ = static_cast<Segment*>(mem);
  if (created) {
    segment_->now.store(start_ns);
    segment_->ready.store(1, std::memory_order_release);
  }
}

SharedClock::SharedClock(AttachOnly, const std::string& name, Segment* segment)
    : name_(name), segment_(segment) {}

SharedClock::~SharedClock() {
  if (segment_) munmap(segment_, sizeof(Segment));
}

void SharedClock::set(std::int64_t now_ns) noexcept {
  segment_->now.store(now_ns, std::memory_order_release);
  changed();
}

void SharedClock::advance(std::int64_t delta_ns) noexcept {
  segment_->now.fetch_add(delta_ns, std::memory_order_acq_rel);
  changed();
}

// Sequentially consistent against waitForChange(): either the sleeper has registered (then it
// is woken) or its futex compare sees the new count (then it does not sleep).
void SharedClock::changed() noexcept {
  segment_->changes.fetch_add(1, std::memory_order_seq_cst);
  if (segment_->waiters.load(std::memory_order_seq_cst) != 0) {
    syscall(SYS_futex, &segment_->changes, FUTEX_WAKE, INT32_MAX, nullptr, nullptr, 0);
  }
}

void SharedClock::waitForChange(std::uint32_t seen, std::int64_t timeout_ns) const noexcept {
  if (timeout_ns <= 0) return;
  segment_->waiters.fetch_add(1, std::memory_order_seq_cst);
  if (segment_->changes.load(std::memory_order_seq_cst) == seen) {
    const timespec timeout{static_cast<time_t>(timeout_ns / 1'000'000'000),
                           static_cast<long>(timeout_ns % 1'000'000'000)};
    syscall(SYS_futex, &segment_->changes, FUTEX_WAIT, seen, &timeout, nullptr, 0);
  }
  segment_->waiters.fetch_sub(1, std::memory_order_seq_cst);
}

std::unique_ptr<SharedClock> SharedClock::tryAttach(const std::string& name) {
  const int fd = shm_open(shmObjectName(name).c_str(), O_RDWR, 0660);
  if (fd < 0) {
    if (errno == ENOENT) return nullptr;
    throw std::runtime_error("shared clock '" + name +
                             "': shm_open failed: " + std::strerror(errno));
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || st.st_size < static_cast<off_t>(sizeof(Segment))) {
    close(fd);
    return nullptr;  // created, not sized yet
  }
  void* mem = mmap(nullptr, sizeof(Segment), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (mem == MAP_FAILED)
    throw std::runtime_error("shared clock '" + name + "': mmap failed: " + std::strerror(errno));
  auto* segment = static_cast<Segment*>(mem);
  if (segment->ready.load(std::memory_order_acquire) == 0) {
    munmap(mem, sizeof(Segment));
    return nullptr;  // sized, its start time not written yet
  }
  return std::unique_ptr<SharedClock>(new SharedClock(AttachOnly{}, name, segment));
}

std::unique_ptr<SharedClock> SharedClock::openWhenReady(const std::string& name, double timeout_s,
                                                        const std::atomic<bool>& stop) {
  return openWhenReady(name, timeout_s, [&stop] { return stop.load(); });
}

std::unique_ptr<SharedClock> SharedClock::openWhenReady(
    const std::string& name, double timeout_s, const std::function<bool()>& stop_requested) {
  checkName(name);
  const double deadline = monotonicS() + timeout_s;
  for (;;) {
    if (stop_requested()) return nullptr;
    if (auto clock = tryAttach(name)) return clock;
    if (monotonicS() >= deadline) {
      char seconds[32];
      std::snprintf(seconds, sizeof(seconds), "%.1f", timeout_s);
      throw std::runtime_error("shared clock '" + name + "' (" + shmObjectName(name) +
                               ") did not appear within " + seconds +
                               " s: is the simulator (ius-sim --clock " + name + ") running?");
    }
    const timespec pause{0, 10'000'000};
    nanosleep(&pause, nullptr);
  }
}

void SharedClock::unlink(const std::string& name) {
  shm_unlink(shmObjectName(name).c_str());
}

}  // namespace ius::can
