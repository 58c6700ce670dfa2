#include "ipc/shared_memory.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace ius::ipc {
namespace {

[[noreturn]] void fail(const std::string& name, const char* call, int error) {
  throw IpcError("shared memory '" + name + "': " + call + " failed: " + std::strerror(error));
}

ShmIdentity identityOf(const struct stat& info) {
  return {static_cast<std::uint64_t>(info.st_dev), static_cast<std::uint64_t>(info.st_ino)};
}

}  // namespace

std::string ShmIdentity::describe() const {
  return "dev " + std::to_string(device) + " inode " + std::to_string(inode);
}

std::optional<ShmIdentity> shmIdentity(const std::string& name) {
  checkShmName(name);
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) {
    if (errno == ENOENT) return std::nullopt;
    fail(name, "shm_open", errno);
  }
  struct stat info {};
  const int result = fstat(fd, &info);
  const int error = errno;
  close(fd);
  if (result != 0) fail(name, "fstat", error);
  return identityOf(info);
}

void checkShmName(const std::string& name) {
  if (name.size() < 2 || name.size() > 250 || name[0] != '/' ||
      name.find('/', 1) != std::string::npos) {
    throw IpcError("shared memory name '" + name +
                   "' is invalid (expected '/name': a leading '/', no other '/', 2..250 chars)");
  }
}

SharedMemoryRegion SharedMemoryRegion::create(const std::string& name, std::size_t size) {
  checkShmName(name);
  if (size == 0) throw IpcError("shared memory '" + name + "': size 0 requested");
  shm_unlink(name.c_str());  // a stale region of a crashed run must not be reused
  const int fd = shm_open(name.c_str(), O_CREAT | O_EXCL | O_RDWR, 0660);
  if (fd < 0) fail(name, "shm_open(O_CREAT)", errno);
  if (ftruncate(fd, static_cast<off_t>(size)) != 0) {
    const int error = errno;
    close(fd);
    shm_unlink(name.c_str());
    fail(name, "ftruncate", error);
  }
  struct stat info {};
  if (fstat(fd, &info) != 0) {
    const int error = errno;
    close(fd);
    shm_unlink(name.c_str());
    fail(name, "fstat", error);
  }
  void* data = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  const int error = errno;
  close(fd);
  if (data == MAP_FAILED) {
    shm_unlink(name.c_str());
    fail(name, "mmap", error);
  }
  SharedMemoryRegion region;
  region.name_ = name;
  region.data_ = data;
  region.size_ = size;
  region.identity_ = identityOf(info);
  region.owner_ = true;
  return region;
}

SharedMemoryRegion SharedMemoryRegion::open(const std::string& name, bool writable) {
  checkShmName(name);
  const int fd = shm_open(name.c_str(), writable ? O_RDWR : O_RDONLY, 0);
  if (fd < 0) fail(name, "shm_open", errno);
  struct stat info {};
  if (fstat(fd, &info) != 0) {
    const int error = errno;
    close(fd);
    fail(name, "fstat", error);
  }
  if (info.st_size <= 0) {
    close(fd);
    throw IpcError("shared memory '" + name + "' is empty (size " + std::to_string(info.st_size) +
                   "): its writer has not set it up");
  }
  const auto size = static_cast<std::size_t>(info.st_size);
  // Readers also map PROT_WRITE when asked: seqlock readers only load, but tests corrupt regions.
  void* data =
      mmap(nullptr, size, writable ? PROT_READ | PROT_WRITE : PROT_READ, MAP_SHARED, fd, 0);
  const int error = errno;
  close(fd);
  if (data == MAP_FAILED) fail(name, "mmap", error);
  SharedMemoryRegion region;
  region.name_ = name;
  region.data_ = data;
  region.size_ = size;
  region.identity_ = identityOf(info);
  region.owner_ = false;
  return region;
}

SharedMemoryRegion::SharedMemoryRegion(SharedMemoryRegion&& other) noexcept
    : name_(std::move(other.name_)),
      data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)),
      identity_(std::exchange(other.identity_, {})),
      owner_(std::exchange(other.owner_, false)) {}

SharedMemoryRegion& SharedMemoryRegion::operator=(SharedMemoryRegion&& other) noexcept {
  if (this != &other) {
    release();
    name_ = std::move(other.name_);
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    identity_ = std::exchange(other.identity_, {});
    owner_ = std::exchange(other.owner_, false);
  }
  return *this;
}

SharedMemoryRegion::~SharedMemoryRegion() {
  release();
}

void SharedMemoryRegion::release() noexcept {
  if (data_ != nullptr) munmap(data_, size_);
  if (owner_) {
    // Unlink only our own object: a writer restarted meanwhile owns the name now, and removing
    // it would cut its readers off. (A creator that replaces the name between this check and
    // the unlink still loses it: a window of two system calls.)
    try {
      if (shmIdentity(name_) == std::optional<ShmIdentity>(identity_)) shm_unlink(name_.c_str());
    } catch (...) {  // cannot tell whose object the name is: leave it alone
    }
  }
  data_ = nullptr;
  size_ = 0;
  identity_ = {};
  owner_ = false;
}

}  // namespace ius::ipc
