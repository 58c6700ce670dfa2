#include "drivers/can/shared_clock.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ius::can {

namespace {
std::string shmName(const std::string& name) {
  return "/ius_clock_" + name;
}
struct Segment {
  std::atomic<std::int64_t> now;
  std::atomic<std::uint32_t> ready;
};
}  // namespace

SharedClock::SharedClock(const std::string& name, std::int64_t start_ns) {
  if (name.empty() || name.find('/') != std::string::npos) {
    throw std::runtime_error("shared clock name '" + name +
                             "' is invalid: expected a non-empty name without '/'");
  }
  bool created = true;
  int fd = shm_open(shmName(name).c_str(), O_RDWR | O_CREAT | O_EXCL, 0660);
  if (fd < 0 && errno == EEXIST) {
    created = false;
    fd = shm_open(shmName(name).c_str(), O_RDWR, 0660);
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

SharedClock::~SharedClock() {
  if (now_) munmap(now_, sizeof(Segment));
}

void SharedClock::unlink(const std::string& name) {
  shm_unlink(shmName(name).c_str());
}

}  // namespace ius::can
