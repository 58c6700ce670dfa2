#include "control/runtime/instance_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace ius::runtime {

InstanceLock::InstanceLock(const std::filesystem::path& socket_path)
    : lock_path_(socket_path.string() + ".lock") {
  fd_ = ::open(lock_path_.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0640);
  if (fd_ < 0) {
    throw std::runtime_error("command socket lock '" + lock_path_.string() +
                             "': cannot open: " + std::strerror(errno));
  }
  struct stat info {};
  if (::fstat(fd_, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("command socket lock '" + lock_path_.string() +
                             "' is not a regular file");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw std::runtime_error("another ius-control holds " + socket_path.string() + " (lock '" +
                               lock_path_.string() + "' is held)");
    }
    throw std::runtime_error("command socket lock '" + lock_path_.string() +
                             "': flock failed: " + std::strerror(error));
  }
}

InstanceLock::~InstanceLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace ius::runtime
