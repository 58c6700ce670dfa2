// The board loader: the sim board loads, and every kind of bad input is an error that names the
// file, the field path, the value and what was expected.
#include <filesystem>
#include <fstream>
#include <functional>

#include <yaml-cpp/yaml.h>
#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "board/board_error.hpp"

namespace {

using namespace ius;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

const fs::path kSimBoard = fs::path(IUS_BOARDS_DIR) / "sim";

// Copies the sim board to a scratch folder, applies `edit` to its YAML and returns the folder.
fs::path editedBoard(const std::string& tag, const std::function<void(YAML::Node&)>& edit) {
  const fs::path dir = fs::temp_directory_path() / ("ius_board_test_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kSimBoard / "panda.urdf", dir / "panda.urdf");
  YAML::Node root = YAML::LoadFile((kSimBoard / "board.yaml").string());
  edit(root);
  std::ofstream(dir / "board.yaml") << YAML::Dump(root);
  return dir;
}

std::string loadError(const fs::path& dir) {
  try {
    board::loadBoard(dir);
  } catch (const board::BoardError& error) {
    return error.what();
  }
  FAIL("the board was accepted");
  return {};
}

}  // namespace

TEST_CASE("the sim board loads with every section", "[board]") {
  const board::Board board = board::loadBoard(kSimBoard);
  CHECK(board.name == "sim");
  CHECK(board.simulated);
  CHECK(fs::is_regular_file(board.robot.urdf));
  CHECK(board.control.rate_hz == 1000.0);
  REQUIRE(board.frame("probe_tcp") != nullptr);
  REQUIRE(board.frame("camera") != nullptr);
  CHECK(board.limits.force.contact_warn_n == 2.0);
  CHECK(board.limits.force.contact_limit_n == 3.0);
  CHECK(board.limits.joints.torque_rate_max_nm_per_s == 1000.0);
  CHECK(board.drives.size() == 7);
  REQUIRE(board.ft.has_value());
  CHECK(board.bus(board.ft->bus) != nullptr);
  CHECK(board.ft->on_flange.xyz.z() == board.frame("ft_sensor")->on_flange.xyz.z());
  REQUIRE(board.camera.has_value());
  REQUIRE(board.markers.has_value());
  CHECK(board.markers->ids.size() == 4);
  CHECK(board.scan.orientation_smoothing_m == 0.003);
  CHECK(board.scan.orientation_face_length_m == 0.04);
  CHECK_FALSE(board.scan.orientation_face_resting);
  CHECK(board.scan.tangent.velocity == 0.01);
  CHECK(board.gains.surface.orientation_jacobian == board::OrientationJacobian::kDecoupled);
  CHECK(board.gains.friction_compensation.fraction == 0.8);
  CHECK(board.gains.friction_compensation.model.phi1[3] == board.plant->friction.phi1[3]);
}

TEST_CASE("scan and friction-compensation fields are checked by name", "[board][bad-input]") {
  const auto smoothing =
      editedBoard("smoothing", [](YAML::Node& b) { b["scan"]["orientation_smoothing_m"] = -0.01; });
  CHECK_THAT(loadError(smoothing), Contains("scan.orientation_smoothing_m = '-0.01'"));
  const auto face_model = editedBoard(
      "face_model", [](YAML::Node& b) { b["scan"]["orientation_face_model"] = "flat"; });
  CHECK_THAT(loadError(face_model),
             Contains("scan.orientation_face_model = 'flat'") && Contains("resting"));
  const auto jerk = editedBoard("jerk", [](YAML::Node& b) { b["scan"]["normal"]["jerk"] = 0; });
  CHECK_THAT(loadError(jerk), Contains("scan.normal.jerk = '0'") && Contains("> 0"));
  const auto coupling = editedBoard("coupling", [](YAML::Node& b) {
    b["gains"]["surface"]["orientation_jacobian"] = "approximate";
  });
  CHECK_THAT(loadError(coupling),
             Contains("gains.surface.orientation_jacobian = 'approximate'") && Contains("exact"));
  const auto fraction = editedBoard(
      "fraction", [](YAML::Node& b) { b["gains"]["friction_compensation"]["fraction"] = 1.5; });
  CHECK_THAT(loadError(fraction), Contains("gains.friction_compensation.fraction = '1.5'"));
  const auto slope = editedBoard(
      "slope", [](YAML::Node& b) { b["gains"]["friction_compensation"]["phi2"][0] = -1; });
  CHECK_THAT(loadError(slope), Contains("gains.friction_compensation.phi2"));
}

TEST_CASE("a missing field names its path", "[board][bad-input]") {
  const auto dir = editedBoard("missing", [](YAML::Node& b) { b["control"].remove("rate_hz"); });
  const std::string error = loadError(dir);
  CHECK_THAT(error, Contains("board.yaml") && Contains("control.rate_hz") && Contains("(missing)"));
}

TEST_CASE("a wrong type names the value and what was expected", "[board][bad-input]") {
  const auto dir = editedBoard("type", [](YAML::Node& b) { b["control"]["rate_hz"] = "fast"; });
  CHECK_THAT(loadError(dir),
             Contains("control.rate_hz = 'fast'") && Contains("expected a finite number"));
}

TEST_CASE("an out-of-range value is rejected with the range", "[board][bad-input]") {
  const auto dir = editedBoard("range", [](YAML::Node& b) { b["control"]["rt_priority"] = 150; });
  CHECK_THAT(loadError(dir), Contains("control.rt_priority = '150'") && Contains("[1, 99]"));
}

TEST_CASE("a negative force limit is rejected", "[board][bad-input]") {
  const auto dir =
      editedBoard("force", [](YAML::Node& b) { b["limits"]["force"]["contact_limit_n"] = -3; });
  CHECK_THAT(loadError(dir), Contains("limits.force.contact_limit_n = '-3'") && Contains("> 0"));
}

TEST_CASE("a force limit below its warning level is rejected", "[board][bad-input]") {
  const auto dir =
      editedBoard("warn", [](YAML::Node& b) { b["limits"]["force"]["contact_limit_n"] = 1.5; });
  CHECK_THAT(loadError(dir), Contains("contact_limit_n = '1.5'") && Contains("contact_warn_n"));
}

TEST_CASE("a misspelt key is rejected instead of ignored", "[board][bad-input]") {
  const auto dir = editedBoard("typo", [](YAML::Node& b) {
    b["gains"]["surface"]["stifness"] = b["gains"]["surface"]["stiffness"];
  });
  CHECK_THAT(loadError(dir), Contains("gains.surface.stifness") && Contains("unknown field"));
}

TEST_CASE("a list of the wrong length is rejected", "[board][bad-input]") {
  const auto dir = editedBoard("length", [](YAML::Node& b) {
    YAML::Node stiffness;
    for (int i = 0; i < 5; ++i) stiffness.push_back(100);
    b["gains"]["surface"]["stiffness"] = stiffness;
  });
  CHECK_THAT(loadError(dir),
             Contains("gains.surface.stiffness") && Contains("a list of 6 numbers"));
}

TEST_CASE("joint limits must be ordered", "[board][bad-input]") {
  const auto dir =
      editedBoard("order", [](YAML::Node& b) { b["limits"]["joints"]["position_max"][3] = -3.5; });
  CHECK_THAT(loadError(dir), Contains("limits.joints.position_max") && Contains("position_min"));
}

TEST_CASE("a drive on an unknown bus is rejected", "[board][bad-input]") {
  const auto dir = editedBoard("bus", [](YAML::Node& b) { b["drives"][2]["bus"] = "can9"; });
  CHECK_THAT(loadError(dir), Contains("drives[2].bus = 'can9'") && Contains("a bus in 'buses'"));
}

TEST_CASE("two nodes with one id on one bus are rejected", "[board][bad-input]") {
  const auto dir = editedBoard("node", [](YAML::Node& b) {
    b["drives"][1]["bus"] = b["drives"][0]["bus"];
    b["drives"][1]["node_id"] = b["drives"][0]["node_id"].as<int>();
  });
  CHECK_THAT(loadError(dir), Contains("drives[1].node_id") && Contains("not used by another node"));
}

TEST_CASE("a node id outside CANopen's range is rejected", "[board][bad-input]") {
  const auto dir = editedBoard("nodeid", [](YAML::Node& b) { b["drives"][0]["node_id"] = 200; });
  CHECK_THAT(loadError(dir), Contains("drives[0].node_id = '200'") && Contains("[1, 127]"));
}

TEST_CASE("a missing URDF is rejected with the folder searched", "[board][bad-input]") {
  const auto dir = editedBoard("urdf", [](YAML::Node& b) { b["robot"]["urdf"] = "nope.urdf"; });
  CHECK_THAT(loadError(dir), Contains("robot.urdf = 'nope.urdf'") && Contains("a URDF file"));
}

TEST_CASE("a required tool frame is missing", "[board][bad-input]") {
  const auto dir =
      editedBoard("frame", [](YAML::Node& b) { b["robot"]["frames"].remove("probe_tcp"); });
  CHECK_THAT(loadError(dir), Contains("robot.frames.probe_tcp") && Contains("(missing)"));
}

TEST_CASE("a non-physical payload inertia is rejected", "[board][bad-input]") {
  const auto dir = editedBoard("inertia", [](YAML::Node& b) {
    b["robot"]["payloads"][1]["inertia"][2] = 1.0;  // izz > ixx + iyy
  });
  CHECK_THAT(loadError(dir),
             Contains("robot.payloads[1].inertia") && Contains("triangle inequality"));
}

TEST_CASE("a keep-out plane needs a non-zero normal", "[board][bad-input]") {
  const auto dir = editedBoard("normal", [](YAML::Node& b) {
    for (int i = 0; i < 3; ++i) b["limits"]["keep_out_plane"]["normal"][i] = 0;
  });
  CHECK_THAT(loadError(dir), Contains("limits.keep_out_plane.normal") && Contains("non-zero"));
}

TEST_CASE("the free-space speed zone is checked against the stop it must allow",
          "[board][bad-input]") {
  const board::Board sim = board::loadBoard(kSimBoard);
  REQUIRE(sim.limits.free_space.enabled);
  CHECK(sim.limits.free_space.probe_speed_max_m_s > sim.limits.probe_speed_max_m_s);
  CHECK(sim.limits.free_space.clearance_m >=
        sim.limits.free_space.probe_speed_max_m_s * sim.limits.stop1_duration_s);

  auto zone = [](YAML::Node& b) -> YAML::Node { return b["limits"]["free_space"]; };
  CHECK_THAT(loadError(editedBoard("fs_slow",
                                   [&](YAML::Node& b) { zone(b)["probe_speed_max_m_s"] = 0.04; })),
             Contains("limits.free_space.probe_speed_max_m_s = '0.04") &&
                 Contains("above limits.probe_speed_max_m_s (0.05 m/s)"));
  CHECK_THAT(loadError(editedBoard("fs_iso",
                                   [&](YAML::Node& b) { zone(b)["probe_speed_max_m_s"] = 0.5; })),
             Contains("limits.free_space.probe_speed_max_m_s = '0.5'") && Contains("0.25"));
  // 0.15 m/s braked over the 0.3 s category-1 stop needs 45 mm.
  CHECK_THAT(
      loadError(editedBoard("fs_clear", [&](YAML::Node& b) { zone(b)["clearance_m"] = 0.03; })),
      Contains("limits.free_space.clearance_m = '0.0") && Contains("stop1_duration_s = 0.045 m"));
  CHECK_THAT(loadError(editedBoard("fs_box",
                                   [&](YAML::Node& b) { zone(b)["tissue_box"]["max"][2] = -0.1; })),
             Contains("limits.free_space.tissue_box.max") && Contains("above tissue_box.min"));
  // Without the section one limit holds everywhere.
  const auto plain =
      editedBoard("fs_none", [](YAML::Node& b) { b["limits"].remove("free_space"); });
  CHECK_FALSE(board::loadBoard(plain).limits.free_space.enabled);
}

TEST_CASE("an unreadable or malformed file is rejected", "[board][bad-input]") {
  CHECK_THROWS_WITH(board::loadBoard("/nonexistent/board"), Contains("/nonexistent/board"));
  const fs::path dir = fs::temp_directory_path() / "ius_board_test_yaml";
  fs::create_directories(dir);
  std::ofstream(dir / "board.yaml") << "name: [unclosed\n";
  CHECK_THROWS_WITH(board::loadBoard(dir), Contains("not valid YAML"));
}
