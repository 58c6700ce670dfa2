#include "orchestrator/scratch_space.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include "orchestrator/orchestrator_error.hpp"

namespace ius::orchestrator {

namespace {
std::atomic<int> g_sessions{0};
}  // namespace

ScratchSpace::ScratchSpace(const std::string& stem) {
  std::string pattern = "/tmp/" + stem + "-XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (::mkdtemp(buffer.data()) == nullptr) {
    throw OrchestratorError("cannot create scratch directory '" + pattern +
                            "': " + std::strerror(errno));
  }
  dir_ = buffer.data();
  token_ = "orch" + std::to_string(::getpid()) + "s" + std::to_string(++g_sessions);
}

ScratchSpace::~ScratchSpace() {
  removeSharedMemory();
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

void ScratchSpace::removeSharedMemory() const {
  // Names first, unlinks after: the directory is not changed while it is read.
  std::vector<std::string> mine;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", error)) {
    const std::string name = entry.path().filename().string();
    for (auto at = name.find(token_); at != std::string::npos; at = name.find(token_, at + 1)) {
      const auto after = at + token_.size();
      if (after == name.size() || !std::isdigit(static_cast<unsigned char>(name[after]))) {
        mine.push_back(name);
        break;
      }
    }
  }
  for (const auto& name : mine) ::shm_unlink(("/" + name).c_str());
}

}  // namespace ius::orchestrator
