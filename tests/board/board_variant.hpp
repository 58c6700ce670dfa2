#pragma once
// A copy of boards/sim in a scratch folder with its YAML (or URDF) text patched, for the tests of
// what the loader and the start-up checks refuse. Text, not a YAML round trip: duplicate keys and
// `010` must reach the loader as written.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

namespace ius::test {

struct TextEdit {
  std::string from;
  std::string to;
};

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// Replaces the first `from` by `to`; the test fails when `from` is not in the text.
inline std::string patched(std::string text, const std::vector<TextEdit>& edits) {
  for (const auto& edit : edits) {
    const std::size_t at = text.find(edit.from);
    INFO("patch target: " << edit.from);
    REQUIRE(at != std::string::npos);
    text.replace(at, edit.from.size(), edit.to);
  }
  return text;
}

inline const std::filesystem::path& simBoardDir() {
  static const std::filesystem::path dir = std::filesystem::path(IUS_BOARDS_DIR) / "sim";
  return dir;
}

// Removes every variant folder when the test process ends.
struct VariantFolders {
  std::vector<std::filesystem::path> created;
  ~VariantFolders() {
    std::error_code ignored;
    for (const auto& dir : created) std::filesystem::remove_all(dir, ignored);
  }
};
inline VariantFolders& variantFolders() {
  static VariantFolders folders;
  return folders;
}

// <tmp>/ius_variant_<tag>_<pid>/{board.yaml, panda.urdf} with the given texts (the pid keeps
// concurrent runs, e.g. the Release and the sanitizer build, apart).
inline std::filesystem::path writeBoardVariant(const std::string& tag, const std::string& yaml,
                                               const std::string& urdf) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("ius_variant_" + tag + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  variantFolders().created.push_back(dir);
  std::ofstream(dir / "board.yaml") << yaml;
  std::ofstream(dir / "panda.urdf") << urdf;
  return dir;
}

// boards/sim with the edits applied to its board.yaml and panda.urdf.
inline std::filesystem::path simBoardVariant(const std::string& tag,
                                             const std::vector<TextEdit>& yaml_edits,
                                             const std::vector<TextEdit>& urdf_edits = {}) {
  return writeBoardVariant(tag, patched(readText(simBoardDir() / "board.yaml"), yaml_edits),
                           patched(readText(simBoardDir() / "panda.urdf"), urdf_edits));
}

}  // namespace ius::test
