// The probe's weight in the F/T reading and its compensation after a tare, against hand
// calculation and against the MuJoCo plant (which puts the weight into its sensor reading).
#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "board/board.hpp"
#include "drivers/ft/tool_gravity.hpp"

using namespace ius;

namespace {

board::Board simBoard() {
  return board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
}

}  // namespace

TEST_CASE("the tool's weight in the sensor frame: the probe payload, about the sensor origin") {
  const board::Board board = simBoard();
  const ft::ToolGravity tool(board);
  // Only the probe is marked on_ft_sensor in the sim board.
  CHECK(tool.massKg() == Approx(0.350));
  // Sensor axes = base axes: the weight pulls along -z; its CoM offset gives the moment.
  const ft::Wrench upright = tool.inSensorFrame(Eigen::Matrix3d::Identity());
  CHECK(upright.head<3>().isApprox(Eigen::Vector3d(0, 0, -0.350 * 9.81), 1e-12));
  CHECK((upright.tail<3>() - tool.comInSensor().cross(upright.head<3>())).norm() < 1e-12);
  // Probe pointing down (the sensor flipped about x): the weight reads +z in the sensor frame.
  const Eigen::Matrix3d flipped =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  CHECK(tool.inSensorFrame(flipped).head<3>().isApprox(Eigen::Vector3d(0, 0, 0.350 * 9.81), 1e-12));
}

TEST_CASE("after a tare the compensation removes the weight's turn, and nothing else") {
  const ft::ToolGravity tool(simBoard());
  ft::ToolGravityCompensation compensation(tool);
  const Eigen::Matrix3d at_tare =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const ft::Wrench bias = (ft::Wrench() << 0.3, -0.2, 1.0, 0.01, 0.02, -0.03).finished();
  const ft::Wrench tare = tool.inSensorFrame(at_tare) + bias;  // what the raw sensor read then
  // At the tare's posture the tared reading is already contact-only.
  CHECK(compensation.apply(tool.inSensorFrame(at_tare) + bias - tare, at_tare).norm() < 1e-12);
  // Tilted 20 deg with 1 N of contact along the sensor z: the raw weight change (~1.2 N
  // sideways) is gone, the contact stays.
  const Eigen::Matrix3d tilted =
      at_tare * Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ft::Wrench contact = ft::Wrench::Zero();
  contact[2] = 1.0;
  const ft::Wrench tared = tool.inSensorFrame(tilted) + bias + contact - tare;
  CHECK((tared - contact).head<3>().norm() > 1.0);
  CHECK((compensation.apply(tared, tilted) - contact).norm() < 1e-12);
}
