#pragma once
// A child process started from a binary path, its stdout and stderr going to files. Owned RAII:
// a process still running when its owner goes away is killed and reaped, so a failed test or
// demo never leaves a simulator or controller behind.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace ius::orchestrator {

class ChildProcess {
 public:
  // Starts args[0] with args (no PATH search, no shell). stdout/stderr are truncated files.
  // Throws OrchestratorError naming the binary (or the output file) and the OS error, also when
  // exec fails in the child (reported back through a close-on-exec pipe).
  static ChildProcess spawn(const std::vector<std::string>& args, const std::string& stdout_path,
                            const std::string& stderr_path);

  ChildProcess() = default;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  // Exit code once it has ended: the code it exited with, or 128 + signal if a signal ended it.
  // Reaps without blocking; nullopt while it runs (or if nothing was started).
  std::optional<int> poll();
  bool running() { return pid_ > 0 && !poll(); }
  // Waits up to timeout_s wall seconds; nullopt if it is still running then.
  std::optional<int> wait(double timeout_s);
  // SIGTERM, then up to grace_s for it to end, then SIGKILL. Returns the exit code, or -1 if it
  // had to be killed.
  int stop(double grace_s);
  void kill();  // SIGKILL and reap

  const std::string& binary() const { return binary_; }
  pid_t pid() const { return pid_; }

 private:
  std::string binary_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace ius::orchestrator
