#pragma once
// Where a process finds its board and its sibling programs when the command line does not say,
// so that the same binary works from the build tree and installed (issue 10 item 22):
//   - the --board default is $IUS_BOARD when set and not empty; otherwise boards/<name> in the
//     source tree for a binary that runs from this build tree, and /etc/ius/boards/<name> (the
//     package's conffiles) for any other, i.e. installed, binary. Never the current directory.
//   - a sibling program (ius-bench and ius-demo run ius-sim and ius-control) is the build
//     tree's target for a binary in the build tree, else the one beside the running executable
//     (/proc/self/exe), i.e. <prefix>/bin/<name>.
// Usage in a main:
//   std::string board_dir = ius::paths::defaultBoardDir().string();
//   app.add_option("--board", board_dir, "board folder")->capture_default_str();
#include <filesystem>
#include <string_view>

namespace ius::paths {

inline constexpr std::string_view kBoardEnvVar = "IUS_BOARD";
inline constexpr std::string_view kInstalledBoardsDir = "/etc/ius/boards";

// The running executable (/proc/self/exe); empty if it cannot be read.
std::filesystem::path executablePath();

// True if `executable` lies inside the build tree this library was configured for.
bool inBuildTree(const std::filesystem::path& executable);

// The rule above for given inputs (env_value may be null); defaultBoardDir() applies it to
// $IUS_BOARD and executablePath().
std::filesystem::path defaultBoardDirFor(const char* env_value,
                                         const std::filesystem::path& executable,
                                         std::string_view board_name = "sim");
std::filesystem::path defaultBoardDir(std::string_view board_name = "sim");

// `build_tree_path` for a binary in the build tree, else <dir of executablePath()>/<name>.
std::filesystem::path siblingProgram(std::string_view name,
                                     const std::filesystem::path& build_tree_path);

}  // namespace ius::paths
