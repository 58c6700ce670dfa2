#include "common/board_path.hpp"

#include <cstdlib>
#include <string>
#include <system_error>

namespace ius::paths {

std::filesystem::path executablePath() {
  std::error_code error;
  auto path = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path{} : path;
}

bool inBuildTree(const std::filesystem::path& executable) {
  if (executable.empty()) return false;
  std::error_code error;
  const auto build = std::filesystem::weakly_canonical(IUS_BUILD_TREE_DIR, error);
  if (error) return false;
  const auto self = std::filesystem::weakly_canonical(executable, error);
  if (error) return false;
  // Component-wise prefix: /work/build-x must not match /work/build.
  auto b = build.begin();
  auto s = self.begin();
  for (; b != build.end(); ++b, ++s) {
    if (s == self.end() || *s != *b) return false;
  }
  return true;
}

std::filesystem::path defaultBoardDirFor(const char* env_value,
                                         const std::filesystem::path& executable,
                                         std::string_view board_name) {
  if (env_value != nullptr && *env_value != '\0') return env_value;
  const std::filesystem::path boards = inBuildTree(executable)
                                           ? std::filesystem::path(IUS_SOURCE_BOARDS_DIR)
                                           : std::filesystem::path(kInstalledBoardsDir);
  return boards / std::string(board_name);
}

std::filesystem::path defaultBoardDir(std::string_view board_name) {
  return defaultBoardDirFor(std::getenv(std::string(kBoardEnvVar).c_str()), executablePath(),
                            board_name);
}

std::filesystem::path siblingProgram(std::string_view name,
                                     const std::filesystem::path& build_tree_path) {
  const auto self = executablePath();
  if (self.empty() || inBuildTree(self)) return build_tree_path;
  return self.parent_path() / std::string(name);
}

}  // namespace ius::paths
