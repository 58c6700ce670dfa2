#pragma once
// Shared by the ultrasound tests: the sim board, its phantom, board variants with patched text
// (board.yaml and phantom.yaml copied to a scratch folder), programmatic phantoms (a gelatine
// slab), probe poses in the phantom frame, and PNG output into the build folder.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "ultrasound/phantom/phantom.hpp"
#include "ultrasound/phantom/probe_placement.hpp"

namespace ius::ustest {

namespace fs = std::filesystem;

inline const board::Board& simBoard() {
  static const board::Board board = board::loadBoard(fs::path(IUS_BOARDS_DIR) / "sim");
  return board;
}

inline std::string readText(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

inline std::string patched(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  INFO("patch target: " << from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

// boards/sim copied to <tmp>/ius_us_<tag>_<pid> with the given board.yaml and phantom.yaml.
inline fs::path boardVariant(const std::string& tag, const std::string& board_yaml,
                             const std::string& phantom_yaml) {
  const fs::path source = fs::path(IUS_BOARDS_DIR) / "sim";
  const fs::path dir =
      fs::temp_directory_path() / ("ius_us_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "board.yaml") << board_yaml;
  std::ofstream(dir / "phantom.yaml") << phantom_yaml;
  fs::copy_file(source / "panda.urdf", dir / "panda.urdf");
  return dir;
}

// The board's ultrasound section with a homogeneous gelatine slab (top at z = height) instead
// of the dome: the speckle-statistics and speckle-motion references.
inline board::UsPhantom gelatineSlab(double height = 0.08) {
  board::UsPhantom slab = board::loadUsPhantom(simBoard().ultrasound->phantom_file);
  slab.body = board::UsBody::kSlab;
  slab.height_m = height;
  slab.inclusions.clear();
  return slab;
}

using ultrasound::probeDown;
using ultrasound::probeOnSurface;

inline fs::path outputDir() {
  const fs::path dir = fs::path(IUS_BINARY_DIR) / "ultrasound_images";
  fs::create_directories(dir);
  return dir;
}

}  // namespace ius::ustest
