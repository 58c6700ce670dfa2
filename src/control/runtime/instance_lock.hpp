#pragma once
// One ius-control per command socket: an flock(2) on "<socket>.lock", beside the socket, held
// from construction to destruction (the command server holds it for the process's life). A
// second instance on the same socket path fails to construct it instead of stealing the socket.
// The kernel drops the lock when the process dies, so a crash never leaves a lock behind; the
// file itself is never unlinked (unlinking a lock file lets two processes lock two inodes).
#include <filesystem>

namespace ius::runtime {

class InstanceLock {
 public:
  // Opens (creating it, mode 0640, never following a symlink) and locks "<socket_path>.lock".
  // Throws std::runtime_error "another ius-control holds <socket_path> ..." when the lock is
  // taken, or naming the lock path and errno's text when it cannot be opened (or is not a
  // regular file).
  explicit InstanceLock(const std::filesystem::path& socket_path);
  ~InstanceLock();
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;

  const std::filesystem::path& path() const noexcept { return lock_path_; }

 private:
  std::filesystem::path lock_path_;
  int fd_ = -1;
};

}  // namespace ius::runtime
