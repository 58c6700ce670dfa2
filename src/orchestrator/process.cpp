#include "orchestrator/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>
#include <utility>

#include "orchestrator/orchestrator_error.hpp"

namespace ius::orchestrator {

namespace {

int openOutput(const std::string& path, const std::string& binary) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw OrchestratorError("cannot start '" + binary + "': output file '" + path +
                            "': " + std::strerror(errno));
  }
  return fd;
}

int exitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

ChildProcess ChildProcess::spawn(const std::vector<std::string>& args,
                                 const std::string& stdout_path, const std::string& stderr_path) {
  if (args.empty() || args[0].empty()) throw OrchestratorError("cannot start: no binary given");
  const std::string& binary = args[0];
  const int out = openOutput(stdout_path, binary);
  int err = -1;
  try {
    err = openOutput(stderr_path, binary);
  } catch (...) {
    ::close(out);
    throw;
  }
  // The child writes exec's errno here; the pipe closes on a successful exec.
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    const int error = errno;
    ::close(out);
    ::close(err);
    throw OrchestratorError("cannot start '" + binary + "': pipe: " + std::strerror(error));
  }
  // Everything the child touches is prepared before fork: only async-signal-safe calls after.
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(report[0]);
    if (::dup2(out, STDOUT_FILENO) >= 0 && ::dup2(err, STDERR_FILENO) >= 0) {
      ::execv(argv[0], argv.data());
    }
    const int error = errno;
    [[maybe_unused]] const ssize_t n = ::write(report[1], &error, sizeof(error));
    ::_exit(127);
  }
  const int fork_error = errno;
  ::close(report[1]);
  ::close(out);
  ::close(err);
  if (pid < 0) {
    ::close(report[0]);
    throw OrchestratorError("cannot start '" + binary + "': fork: " + std::strerror(fork_error));
  }
  int exec_error = 0;
  ssize_t n = 0;
  do {
    n = ::read(report[0], &exec_error, sizeof(exec_error));
  } while (n < 0 && errno == EINTR);
  ::close(report[0]);
  if (n == static_cast<ssize_t>(sizeof(exec_error))) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    throw OrchestratorError("cannot start '" + binary + "': " + std::strerror(exec_error));
  }
  ChildProcess child;
  child.binary_ = binary;
  child.pid_ = pid;
  return child;
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : binary_(std::move(other.binary_)),
      pid_(std::exchange(other.pid_, -1)),
      exit_code_(std::exchange(other.exit_code_, std::nullopt)) {}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    kill();
    binary_ = std::move(other.binary_);
    pid_ = std::exchange(other.pid_, -1);
    exit_code_ = std::exchange(other.exit_code_, std::nullopt);
  }
  return *this;
}

ChildProcess::~ChildProcess() {
  kill();
}

std::optional<int> ChildProcess::poll() {
  if (exit_code_ || pid_ <= 0) return exit_code_;
  int status = 0;
  const pid_t done = ::waitpid(pid_, &status, WNOHANG);
  if (done == pid_) {
    exit_code_ = exitCode(status);
  } else if (done < 0 && errno == ECHILD) {
    exit_code_ = -1;  // reaped elsewhere: nothing left to wait for
  }
  return exit_code_;
}

std::optional<int> ChildProcess::wait(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (pid_ > 0 && !poll()) {
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return exit_code_;
}

int ChildProcess::stop(double grace_s) {
  if (pid_ <= 0) return -1;
  if (!poll()) ::kill(pid_, SIGTERM);
  if (const auto code = wait(grace_s)) return *code;
  kill();
  return -1;
}

void ChildProcess::kill() {
  if (pid_ <= 0 || poll()) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  exit_code_ = -1;
}

}  // namespace ius::orchestrator
