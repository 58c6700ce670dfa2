// Issue 10 item 16: what the loader accepted and must refuse, each with one line naming the
// field and the value: limits above the URDF's, force limits above the F/T range, drives that
// name no joint or are out of joint order, duplicate YAML keys, leading-zero (octal) numbers,
// missing drives, and a URDF that is not a tree. Each case is boards/sim with its text patched.
#include <string>

#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "board/board_error.hpp"
#include "board_variant.hpp"

namespace {

using namespace ius;
using Catch::Matchers::Contains;
using test::simBoardVariant;

std::string loadError(const std::filesystem::path& dir) {
  try {
    board::loadBoard(dir);
  } catch (const board::BoardError& error) {
    const std::string message = error.what();
    CHECK(message.find('\n') == std::string::npos);  // one line
    return message;
  }
  FAIL("the board was accepted");
  return {};
}

}  // namespace

TEST_CASE("the shipped boards pass the stricter loader", "[board]") {
  CHECK_NOTHROW(board::loadBoard(IUS_BOARDS_DIR "/sim"));
  CHECK_NOTHROW(board::loadBoard(IUS_BOARDS_DIR "/rtbox"));
}

TEST_CASE("a torque limit above the URDF effort is refused", "[board][bad-input][urdf]") {
  const auto dir = simBoardVariant("torque", {{"torque_max: [87, 87,", "torque_max: [870, 87,"}});
  const std::string error = loadError(dir);
  CHECK_THAT(error, Contains("limits.joints.torque_max[0] = '870'") && Contains("at most 87") &&
                        Contains("'panda_joint1'") && Contains("panda.urdf"));
}

TEST_CASE("a velocity limit above the URDF's is refused", "[board][bad-input][urdf]") {
  const auto dir =
      simBoardVariant("velocity", {{"velocity_max: [2.175, 2.175,", "velocity_max: [50, 2.175,"}});
  CHECK_THAT(loadError(dir), Contains("limits.joints.velocity_max[0] = '50'") &&
                                 Contains("at most 2.175") && Contains("velocity limit"));
}

TEST_CASE("a position range wider than the URDF's is refused", "[board][bad-input][urdf]") {
  const auto upper =
      simBoardVariant("position_max", {{"position_max: [2.8973,", "position_max: [6.0,"}});
  CHECK_THAT(loadError(upper), Contains("limits.joints.position_max[0] = '6.0'") &&
                                   Contains("at most 2.8973") && Contains("'panda_joint1'"));
  const auto lower = simBoardVariant(
      "position_min", {{"position_min: [-2.8973, -1.7628,", "position_min: [-2.8973, -2.5,"}});
  CHECK_THAT(loadError(lower), Contains("limits.joints.position_min[1] = '-2.5'") &&
                                   Contains("at least -1.7628") && Contains("'panda_joint2'"));
}

TEST_CASE("a tighter limit than the URDF's still loads", "[board][urdf]") {
  const auto dir = simBoardVariant("tighter", {{"torque_max: [87, 87,", "torque_max: [50, 87,"},
                                               {"position_max: [2.8973,", "position_max: [1.0,"}});
  const board::Board board = board::loadBoard(dir);
  CHECK(board.limits.joints.torque_max[0] == 50.0);
  CHECK(board.limits.joints.position_max[0] == 1.0);
}

TEST_CASE("a force limit above the F/T sensor's range is refused", "[board][bad-input]") {
  const auto dir = simBoardVariant("force_range", {{"contact_limit_n: 3.0", "contact_limit_n: 300"},
                                                   {"total_limit_n: 5.0", "total_limit_n: 400"}});
  CHECK_THAT(loadError(dir), Contains("limits.force.contact_limit_n = '300'") &&
                                 Contains("below the F/T sensor's range of 145 N"));
  const auto total = simBoardVariant("total_range", {{"total_limit_n: 5.0", "total_limit_n: 145"}});
  CHECK_THAT(loadError(total), Contains("limits.force.total_limit_n = '145'"));
}

TEST_CASE("a drive naming no joint of the URDF is refused", "[board][bad-input][drives]") {
  const auto dir =
      simBoardVariant("drive_name", {{"{joint: panda_joint3,", "{joint: panda_jiont3,"}});
  CHECK_THAT(loadError(dir), Contains("drives[2].joint = 'panda_jiont3'") &&
                                 Contains("a moving joint of panda.urdf") &&
                                 Contains("panda_joint3"));
}

TEST_CASE("drives out of joint order are refused", "[board][bad-input][drives]") {
  // Swapped lines used to be accepted: drives map to joints by position.
  const auto dir =
      simBoardVariant("drive_order", {{"{joint: panda_joint5,", "{joint: SWAP,"},
                                      {"{joint: panda_joint7,", "{joint: panda_joint5,"},
                                      {"{joint: SWAP,", "{joint: panda_joint7,"}});
  CHECK_THAT(loadError(dir), Contains("drives[4].joint = 'panda_joint7'") &&
                                 Contains("expected 'panda_joint5'") &&
                                 Contains("joint order, base to flange"));
}

TEST_CASE("two drives for one joint are refused", "[board][bad-input][drives]") {
  const auto dir =
      simBoardVariant("drive_twice", {{"{joint: panda_joint7,", "{joint: panda_joint6,"}});
  CHECK_THAT(loadError(dir),
             Contains("drives[6].joint = 'panda_joint6'") && Contains("one drive per joint"));
}

TEST_CASE("an empty or short drive list is refused", "[board][bad-input][drives]") {
  const std::string yaml = test::readText(test::simBoardDir() / "board.yaml");
  const std::string urdf = test::readText(test::simBoardDir() / "panda.urdf");
  const std::size_t begin = yaml.find("drives:\n");
  const std::size_t end = yaml.find("\nsensors:");
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  const std::string drives = yaml.substr(begin, end - begin);

  const auto empty = test::writeBoardVariant(
      "drives_empty", yaml.substr(0, begin) + "drives: []\n" + yaml.substr(end), urdf);
  CHECK_THAT(loadError(empty),
             Contains("drives = []") && Contains("one drive for each of the 7 joints (found 0)"));

  const auto absent =
      test::writeBoardVariant("drives_absent", yaml.substr(0, begin) + yaml.substr(end), urdf);
  CHECK_THAT(loadError(absent), Contains("drives = (missing)"));

  const std::size_t last = drives.rfind("  - {joint: panda_joint7");
  REQUIRE(last != std::string::npos);
  const auto six = test::writeBoardVariant(
      "drives_six", yaml.substr(0, begin) + drives.substr(0, last) + yaml.substr(end), urdf);
  CHECK_THAT(loadError(six), Contains("(found 6)"));
}

TEST_CASE("a duplicate YAML key is refused with both lines", "[board][bad-input][yaml]") {
  // yaml-cpp keeps both; a lookup silently took one of them.
  const auto nested =
      simBoardVariant("duplicate_nested", {{"    torque_max: [87, 87, 87, 87, 12, 12, 12]\n",
                                            "    torque_max: [87, 87, 87, 87, 12, 12, 12]\n    "
                                            "torque_max: [80, 80, 80, 80, 12, 12, 12]\n"}});
  const std::string error = loadError(nested);
  CHECK_THAT(error, Contains("limits.joints.torque_max: duplicate key (lines ") &&
                        Contains("expected each key once"));
  const auto top = simBoardVariant("duplicate_top",
                                   {{"simulated: true\n", "simulated: true\nsimulated: false\n"}});
  CHECK_THAT(loadError(top), Contains("simulated: duplicate key (lines 6 and 7)"));
  const auto flow = simBoardVariant(
      "duplicate_flow",
      {{"{name: arm_a, driver: virtual,", "{name: arm_a, driver: virtual, name: arm_c,"}});
  CHECK_THAT(loadError(flow), Contains("buses[0].name: duplicate key"));
}

TEST_CASE("a number with a leading zero is refused, not read as octal",
          "[board][bad-input][yaml]") {
  // rt_priority: 010 used to load as 8.
  const auto priority =
      simBoardVariant("octal_priority", {{"rt_priority: 80", "rt_priority: 010"}});
  CHECK_THAT(loadError(priority),
             Contains("control.rt_priority = '010'") && Contains("without a leading zero"));
  const auto node = simBoardVariant("octal_node", {{"node_id: 1,", "node_id: 01,"}});
  CHECK_THAT(loadError(node), Contains("drives[0].node_id = '01'"));
  const auto rate = simBoardVariant("octal_rate", {{"rate_hz: 1000\n", "rate_hz: 01000\n"}});
  CHECK_THAT(loadError(rate), Contains("control.rate_hz = '01000'"));
  // Hex CAN ids and plain decimals stay as they were.
  const board::Board board = board::loadBoard(IUS_BOARDS_DIR "/sim");
  CHECK(board.ft->base_id == 0x020);
  CHECK(board.control.rt_priority == 80);
}

TEST_CASE("a URDF that is not a tree is refused by the loader", "[board][bad-input][urdf]") {
  // A joint whose child is an ancestor: panda_link2 gets a second parent.
  const auto dir = simBoardVariant(
      "urdf_loop", {},
      {{"  <link name=\"panda_link8\"/>",
        "  <link name=\"panda_link8\"/>\n  <joint name=\"loop_back\" type=\"fixed\">\n"
        "    <parent link=\"panda_link5\"/><child link=\"panda_link2\"/>\n  </joint>"}});
  CHECK_THAT(loadError(dir), Contains("robot.urdf = 'panda.urdf'") &&
                                 Contains("link 'panda_link2' has two parent joints") &&
                                 Contains("'loop_back'"));
}

TEST_CASE("an rt_cpu this machine lacks still loads: the start-up checks refuse it",
          "[board][rt_cpu]") {
  // The board describes its target machine; the host check is apps/checks (rt_cpu).
  const auto dir = simBoardVariant("rt_cpu_far", {{"rt_cpu: 1", "rt_cpu: 1000"}});
  CHECK(board::loadBoard(dir).control.rt_cpu == 1000);
}
