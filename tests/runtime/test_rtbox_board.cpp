#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "board/board.hpp"
#include "control/runtime/rt_check.hpp"

namespace {

std::string unitValue(const std::string& unit_file, const std::string& key) {
  std::ifstream file(std::string(IUS_SOURCE_DIR) + "/deploy/systemd/" + unit_file);
  REQUIRE(file.good());
  for (std::string line; std::getline(file, line);) {
    if (line.rfind(key + "=", 0) == 0) return line.substr(key.size() + 1);
  }
  FAIL(unit_file << " has no " << key << "=");
  return {};
}

}  // namespace

TEST_CASE("rtbox board: loads with the same loader as the sim board", "[runtime][board]") {
  const auto board = ius::board::loadBoard(IUS_BOARDS_DIR "/rtbox");
  CHECK(board.name == "rtbox");
  CHECK_FALSE(board.simulated);
  CHECK_FALSE(board.plant.has_value());
  // Classic CiA 301 on every bus (issue 16): one joint per bus (seven) plus the F/T bus.
  REQUIRE(board.buses.size() == 8);
  for (const auto& bus : board.buses) CHECK(bus.driver == ius::board::BusDriver::kSocketCan);
  for (const auto& bus : board.buses) CHECK_FALSE(bus.fd);
  CHECK(board.bus("arm_a")->interface == "can0");
  CHECK(board.bus("ft")->interface == "can2");
  REQUIRE(board.ft.has_value());
  CHECK(board.ft->bus == "ft");
  CHECK(board.ft->base_id == 0x020);
  REQUIRE(board.camera.has_value());
  CHECK(board.camera->source == "v4l2");
  CHECK(board.camera->color_device.rfind("/dev/video", 0) == 0);
  CHECK(board.camera->depth_device.rfind("/dev/video", 0) == 0);
  CHECK(board.drives.size() == 7);
  // Same arm as the sim board: the robot and its limits are not the part that differs.
  const auto sim = ius::board::loadBoard(IUS_BOARDS_DIR "/sim");
  CHECK(std::filesystem::equivalent(board.robot.urdf, sim.robot.urdf));
  CHECK(board.limits.joints.torque_max == sim.limits.joints.torque_max);
  CHECK(board.control.rate_hz == sim.control.rate_hz);
}

TEST_CASE("rtbox board: the systemd unit pins ius-control to the board's RT CPU",
          "[runtime][board]") {
  const auto board = ius::board::loadBoard(IUS_BOARDS_DIR "/rtbox");
  // CPUAffinity is space-separated CPUs or ranges.
  std::string affinity = unitValue("ius-control.service", "CPUAffinity");
  for (auto& c : affinity) c = c == ' ' ? ',' : c;
  const auto cpus = ius::runtime::parseCpuList(affinity);
  REQUIRE(cpus.has_value());
  CHECK(std::find(cpus->begin(), cpus->end(), board.control.rt_cpu) != cpus->end());
  CHECK(std::stoi(unitValue("ius-control.service", "LimitRTPRIO")) >= board.control.rt_priority);
  CHECK(unitValue("ius-control.service", "LimitMEMLOCK") == "infinity");
  CHECK_THAT(unitValue("ius-control.service", "ExecStart"),
             Catch::Contains("--board /etc/ius/boards/rtbox"));  // conffiles (item 22)
  // The perception unit stays off the RT CPU.
  std::string perception = unitValue("ius-perception.service", "CPUAffinity");
  const auto perception_cpus = ius::runtime::parseCpuList(perception);
  REQUIRE(perception_cpus.has_value());
  CHECK(std::find(perception_cpus->begin(), perception_cpus->end(), board.control.rt_cpu) ==
        perception_cpus->end());
}
