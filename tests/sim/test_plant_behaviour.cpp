// The plant as a device: torque saturation, joint limits, input validation, seeded noise,
// determinism, and the board's plant section.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "board/board_error.hpp"
#include "sim/plant/analytic_tissue.hpp"
#include "sim/plant/plant.hpp"
#include "sim_test_board.hpp"

using ius::sim::JointVector;
using ius::sim::Plant;
using ius::sim::PlantOptions;

TEST_CASE("The sim board's plant section holds the identified Gaz friction and the noise") {
  const auto board = ius::sim::testing::simBoard();
  REQUIRE(board.plant.has_value());
  CHECK(board.plant->friction.phi1[3] == Approx(1.2794));
  CHECK(board.plant->friction.phi2[5] == Approx(17.133));
  CHECK(board.plant->friction.phi3[2] == Approx(-0.04607));
  CHECK(board.plant->timestep_s == Approx(0.0005));
  CHECK(board.plant->noise.force_n > 0.0);
  CHECK(board.plant->tissue.winkler_modulus_n_per_m3 * board.plant->tissue.face_length_m *
            board.plant->tissue.face_width_m ==
        Approx(300.0));
}

namespace {

std::filesystem::path boardCopyWith(const std::string& from, const std::string& to) {
  const std::filesystem::path source = std::string(IUS_BOARDS_DIR) + "/sim";
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ius_plant_board_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(source / "panda.urdf", dir / "panda.urdf",
                             std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(source / "board.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  std::ofstream(dir / "board.yaml") << text;
  return dir;
}

}  // namespace

TEST_CASE("A bad plant field is rejected naming the field and the value") {
  // The plant's phi2 (the one followed by the noise section; gains.friction_compensation has the
  // same numbers).
  const std::string plant_phi =
      "    phi3: [0.039533, 0.025882, -0.04607, 0.036194, 0.026226, "
      "-0.021047, 0.0035526]\n  noise:";
  const auto dir = boardCopyWith(
      "phi2: [5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336]\n" + plant_phi,
      "phi2: [-5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336]\n" + plant_phi);
  try {
    ius::board::loadBoard(dir);
    FAIL("loadBoard accepted a negative phi2");
  } catch (const ius::board::BoardError& error) {
    const std::string message = error.what();
    INFO(message);
    CHECK(message.find("plant.friction.phi2") != std::string::npos);
    CHECK(message.find("-5.1181") != std::string::npos);
  }
  const auto dir2 = boardCopyWith("samples_width: 6", "samples_wdth: 6");
  CHECK_THROWS_AS(ius::board::loadBoard(dir2), ius::board::BoardError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("The plant rejects a board it cannot simulate") {
  auto board = ius::sim::testing::simBoard();
  auto no_flange = board;
  no_flange.robot.flange_link = "panda_link9";
  CHECK_THROWS_WITH(Plant(no_flange), Catch::Contains("panda_link9"));
  auto no_urdf = board;
  no_urdf.robot.urdf = "/nonexistent/robot.urdf";
  CHECK_THROWS_AS(Plant(no_urdf), ius::sim::PlantError);
}

TEST_CASE("Torques saturate at the board's limits, bad torques and steps are rejected") {
  const auto board = ius::sim::testing::simBoard();
  Plant plant(board);
  JointVector tau;
  tau << 200, -200, 10, 0, 50, -50, 1;
  plant.setTorque(tau);
  JointVector expected;
  expected << 87, -87, 10, 0, 12, -12, 1;
  CHECK(plant.state().tau_applied == expected);
  JointVector bad = tau;
  bad[2] = std::nan("");
  CHECK_THROWS_AS(plant.setTorque(bad), std::invalid_argument);
  CHECK(plant.state().tau_applied == expected);  // last good kept
  CHECK_THROWS_AS(plant.step(0.00073), std::invalid_argument);
  CHECK_THROWS_AS(plant.step(0.0), std::invalid_argument);
}

TEST_CASE("MuJoCo keeps the URDF joint limits") {
  const auto board = ius::sim::testing::simBoard();
  PlantOptions options;
  options.sensor_noise = false;
  options.gravity = Eigen::Vector3d::Zero();
  Plant plant(board, options);
  JointVector q = ius::sim::testing::homePosture();
  q[6] = 2.7;
  plant.reset(q);
  JointVector tau = JointVector::Zero();
  tau[6] = 1.0;  // pushes joint 7 into its upper limit 2.8973
  plant.setTorque(tau);
  double highest = 0.0;
  for (int k = 0; k < 1000; ++k) {
    plant.step(0.001);
    highest = std::max(highest, plant.state().q_true[6]);
  }
  INFO("highest q7 " << highest);
  const double limit = board.limits.joints.position_max[6];
  CHECK(highest > limit - 0.01);                            // it got there
  CHECK(highest < limit + 0.1);                             // and was stopped (soft limit)
  CHECK(std::abs(plant.state().q_true[6] - limit) < 0.01);  // where it rests
}

TEST_CASE("Sensor noise is seeded: same seed same run, other seed other noise") {
  const auto board = ius::sim::testing::simBoard();
  const JointVector q0 = ius::sim::testing::homePosture();
  ius::sim::PlaneTissue plane(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d::UnitZ());
  auto run = [&](std::uint64_t seed) {
    PlantOptions options;
    options.seed = seed;
    Plant plant(board, options);
    plant.reset(q0);
    // The tissue surface 3 mm above the probe face: contact from the start.
    const Eigen::Vector3d tcp = plant.state().probe_tcp.translation();
    ius::sim::PlaneTissue tissue(tcp + Eigen::Vector3d(0, 0, 0.003), Eigen::Vector3d::UnitZ());
    plant.setTissue(&tissue);
    std::vector<double> trace;
    JointVector tau = JointVector::Zero();
    for (int k = 0; k < 300; ++k) {
      tau = plant.biasForces(plant.state().q, JointVector::Zero());  // crude gravity hold
      plant.setTorque(tau);
      plant.step(0.001);
      const auto& s = plant.state();
      for (int i = 0; i < 7; ++i) trace.push_back(s.q[i]);
      for (int i = 0; i < 6; ++i) trace.push_back(s.wrench[i]);
    }
    return trace;
  };
  const auto a = run(11);
  const auto b = run(11);
  const auto c = run(12);
  CHECK(a == b);
  CHECK(a != c);
}

TEST_CASE("Noise has the board's standard deviation and zero mean") {
  const auto board = ius::sim::testing::simBoard();
  Plant plant(board);
  plant.reset(ius::sim::testing::homePosture());
  const auto& sigma = board.plant->noise;
  double sum_q = 0, sum_q2 = 0, sum_f = 0, sum_f2 = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    plant.setTorque(plant.biasForces(plant.state().q_true, JointVector::Zero()));
    plant.step(0.001);
    const auto& s = plant.state();
    const double eq = s.q[3] - s.q_true[3];
    const double ef = s.wrench[2] - s.wrench_true[2];
    sum_q += eq;
    sum_q2 += eq * eq;
    sum_f += ef;
    sum_f2 += ef * ef;
  }
  CHECK(std::sqrt(sum_q2 / n) == Approx(sigma.joint_position_rad).epsilon(0.1));
  CHECK(std::sqrt(sum_f2 / n) == Approx(sigma.force_n).epsilon(0.1));
  CHECK(std::abs(sum_q / n) < 4.0 * sigma.joint_position_rad / std::sqrt(n));
  CHECK(std::abs(sum_f / n) < 4.0 * sigma.force_n / std::sqrt(n));
}
