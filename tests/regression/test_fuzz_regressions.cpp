// Regression tests of the fuzz findings (issue 11 item 5): every input a libFuzzer target crashed
// on (tests/fuzz/regressions/<target>/) is fed to the same entry point in the normal build, which
// must answer it with a clean error. Under test-asan the sanitizers also catch the undefined
// behaviour the fuzz build found, on the very same bytes.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"
#include "drivers/can/candump_log.hpp"
#include "geometry/ply_io.hpp"

using namespace ius;

namespace {

std::filesystem::path regressions(const std::string& target) {
  return std::filesystem::path(IUS_SOURCE_DIR) / "tests" / "fuzz" / "regressions" / target;
}

std::string textOf(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("ius-fuzz-regression-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::vector<std::string> linesOf(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

// candump_log.cpp computed sec * 1000000000 + frac in long long without a range check: a log
// line with more than 9223372036 seconds was signed overflow (UBSan: candump_log.cpp:132 for a
// remote frame, :147 for a data frame) and a wrapped timestamp in a release build.
TEST_CASE("A candump timestamp beyond the int64 nanosecond range is refused naming it",
          "[fuzz_regression][candump]") {
  for (const char* line : {"(14361090552.251000) can0 7FF#R", "(9223372037.000000) can0 123#11",
                           "(9223372036.854775808) can0 123#11"}) {
    INFO(line);
    std::string error;
    CHECK_FALSE(can::parseCandumpLine(line, &error).has_value());
    CHECK_THAT(error, Catch::Contains("timestamp"));
  }
  std::string error;
  const auto largest = can::parseCandumpLine("(9223372036.854775807) can0 123#11", &error);
  REQUIRE(largest.has_value());
  CHECK(largest->frame.timestamp_ns == INT64_MAX);
}

TEST_CASE("Every candump line the fuzzer crashed on parses or is refused cleanly",
          "[fuzz_regression][candump]") {
  int lines = 0;
  for (const auto& file : std::filesystem::directory_iterator(regressions("candump_line"))) {
    for (const std::string& line : linesOf(file.path())) {
      INFO(file.path().filename().string() << ": " << line);
      std::string error;
      const auto entry = can::parseCandumpLine(line, &error);
      CHECK(entry.has_value() == error.empty());
      if (entry) {  // what is accepted is written back as the same frame
        const std::string again = can::formatCandumpLine(entry->frame, entry->interface);
        std::string again_error;
        const auto reparsed = can::parseCandumpLine(again, &again_error);
        INFO("written back: " << again << " " << again_error);
        REQUIRE(reparsed.has_value());
        CHECK(reparsed->frame.raw.can_id == entry->frame.raw.can_id);
        CHECK(reparsed->frame.raw.len == entry->frame.raw.len);
      }
      ++lines;
    }
  }
  CHECK(lines > 0);
}

// ply_io.cpp:282 cast each list value to int unchecked: an index of 3.2e9 (uint), a float index
// that is NaN or out of int range is undefined behaviour (UBSan float-cast-overflow, found with
// clang; GCC's -fsanitize=undefined does not check it), and a release build turned it into
// INT_MIN. The same holds for a list length that is NaN (line 276: the range check passes NaN).
// The reader must refuse such a face naming the element and the value.
TEST_CASE("A PLY face index outside int range or not a number is refused naming the face",
          "[fuzz_regression][ply]") {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar %s vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  const auto withList = [&](const std::string& type, const std::string& face) {
    std::string text = header;
    text.replace(text.find("%s"), 2, type);
    return text + face + "\n";
  };
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"uint_index", withList("uint", "3 0 1 3222270000")},
           {"float_index", withList("float", "3 0 1 1e20")},
           {"nan_index", withList("double", "3 0 1 nan")}}) {
    INFO(name);
    const auto path = writeTemp(name + ".ply", text);
    geometry::TriangleMesh mesh;
    const auto error = geometry::readPly(path.string(), mesh);
    std::filesystem::remove(path);
    REQUIRE(error.has_value());
    CHECK_THAT(*error, Catch::Contains("vertex_indices"));
    CHECK(mesh.triangles.empty());
  }
}

TEST_CASE("Every PLY file the fuzzer crashed on is refused cleanly", "[fuzz_regression][ply]") {
  int files = 0;
  for (const auto& file : std::filesystem::directory_iterator(regressions("ply_reader"))) {
    INFO(file.path().filename().string());
    geometry::TriangleMesh mesh;
    const auto error = geometry::readPly(file.path().string(), mesh);
    REQUIRE(error.has_value());
    CHECK_THAT(*error, Catch::Contains("vertex_indices"));
    ++files;
  }
  CHECK(files > 0);
}

// A joint whose child is its own parent link (panda_joint8: panda_link7 -> panda_link7) makes a
// shared_ptr cycle in urdfdom's parsed tree: the model is refused, but LeakSanitizer reports the
// tree as leaked (urdf::parseURDF), even on urdfdom's error path. Refusing it must not leak: under
// test-asan this case fails on the leak until the URDF is checked before urdfdom builds the tree.
TEST_CASE("A URDF joint that is its own parent is refused without a leak",
          "[fuzz_regression][urdf]") {
  model::ChainSpec spec = model::chainSpecFromBoard(board::loadBoard(IUS_BOARDS_DIR "/sim"));
  for (const auto& file : std::filesystem::directory_iterator(regressions("urdf_model"))) {
    INFO(file.path().filename().string());
    spec.urdf_path = file.path().string();
    CHECK_THROWS_AS(model::buildModel(spec), model::ModelError);
  }
  std::string urdf = textOf(IUS_BOARDS_DIR "/sim/panda.urdf");
  const std::string child = "<parent link=\"panda_link7\"/><child link=\"panda_link8\"/>";
  REQUIRE(urdf.find(child) != std::string::npos);
  urdf.replace(urdf.find(child), child.size(),
               "<parent link=\"panda_link7\"/><child link=\"panda_link7\"/>");
  const auto path = writeTemp("self_parent.urdf", urdf);
  spec.urdf_path = path.string();
  CHECK_THROWS_AS(model::buildModel(spec), model::ModelError);
  std::filesystem::remove(path);
}

// The fuzzer's candump_line crash a6e0985: an 8-digit id 63124857 carries the RTR (0x40000000)
// and error (0x20000000) flag bits in its text; it was taken as an error frame with RTR set,
// which is written back as another frame. Flag bits in an id's text are refused.
TEST_CASE("A candump id with flag bits in its text is refused naming the id",
          "[fuzz_regression][candump]") {
  for (const char* line : {"(1.000000) can0 63124857#DEA0", "(1.000000) can0 E0000001#11",
                           "(1.000000) can0 20000004#R"}) {
    INFO(line);
    std::string error;
    CHECK_FALSE(can::parseCandumpLine(line, &error).has_value());
    CHECK_FALSE(error.empty());
  }
  std::string error;
  const auto extended = can::parseCandumpLine("(1.000000) can0 1FFFFFFF#11", &error);
  REQUIRE(extended.has_value());
  CHECK(extended->frame.raw.can_id == (0x1FFFFFFFu | CAN_EFF_FLAG));
  const auto error_frame =
      can::parseCandumpLine("(1.000000) can0 20000004#0000000000000000", &error);
  REQUIRE(error_frame.has_value());
  CHECK(error_frame->frame.isError());
}
