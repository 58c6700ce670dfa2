#include "drivers/can/shared_clock.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace ius::can {

namespace {
struct Segment {
  std::atomic<std::int64_t> now;
  std::atomic<std::uint32_t> ready;
};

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
  auto* segment = static_cast<Segment*>(mem);
  if (created) {
    segment->now.store(start_ns);
    segment->ready.store(1, std::memory_order_release);
  }
  now_ = &segment->now;
}

SharedClock::SharedClock(AttachOnly, const std::string& name, std::atomic<std::int64_t>* now)
    : name_(name), now_(now) {}

SharedClock::~SharedClock() {
  if (now_) munmap(now_, sizeof(Segment));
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
  return std::unique_ptr<SharedClock>(new SharedClock(AttachOnly{}, name, &segment->now));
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
