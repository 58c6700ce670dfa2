#pragma once
// The names one session owns outside its own memory: a fresh temporary directory (outputs,
// logs, the command socket) and a token that every shared-memory name of the session contains
// (clocks, virtual buses, mesh and state channels). On destruction both are removed: the
// processes leave some of their segments behind on purpose (ius-sim recreates its buses and
// clocks at start), and only the token is known here, not each process's naming scheme.
#include <string>

namespace ius::orchestrator {

class ScratchSpace {
 public:
  // Creates /tmp/<stem>-XXXXXX. Throws OrchestratorError naming the path.
  explicit ScratchSpace(const std::string& stem);
  ~ScratchSpace();
  ScratchSpace(const ScratchSpace&) = delete;
  ScratchSpace& operator=(const ScratchSpace&) = delete;

  const std::string& dir() const { return dir_; }
  std::string path(const std::string& file) const { return dir_ + "/" + file; }
  // Letters and digits only, unique per session in this machine; valid inside any shm name.
  const std::string& token() const { return token_; }

  // Unlinks every /dev/shm segment whose name contains the token (followed by a non-digit or
  // the end, so session 1's token does not match session 12's).
  void removeSharedMemory() const;

 private:
  std::string dir_;
  std::string token_;
};

}  // namespace ius::orchestrator
