// MuJoCo (the plant) and our model (control/model) are two independent implementations of the
// same URDF + payloads: their mass matrices, gravity and Coriolis torques must agree.
#include <random>

#include <catch2/catch.hpp>

#include "control/model/model.hpp"
#include "control/model/model_builder.hpp"
#include "sim/plant/plant.hpp"
#include "sim_test_board.hpp"

using ius::sim::JointMatrix;
using ius::sim::JointVector;
using ius::sim::Plant;
using ius::sim::PlantOptions;

namespace {

JointVector randomConfiguration(const ius::board::Board& board, std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < ius::board::kArmDof; ++i) {
    std::uniform_real_distribution<double> u(board.limits.joints.position_min[i] + 0.05,
                                             board.limits.joints.position_max[i] - 0.05);
    q[i] = u(rng);
  }
  return q;
}

JointVector randomVelocity(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  JointVector v;
  for (int i = 0; i < ius::board::kArmDof; ++i) v[i] = u(rng);
  return v;
}

}  // namespace

TEST_CASE("MuJoCo's mass matrix, gravity and Coriolis torques agree with our model") {
  const auto board = ius::sim::testing::simBoard();
  const Plant plant(board);
  const ius::model::Model model = ius::model::buildModel(board);
  ius::model::Data data;
  std::mt19937_64 rng(7);
  double worst_mass = 0.0, worst_gravity = 0.0, worst_coriolis = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = randomConfiguration(board, rng);
    const JointVector qdot = randomVelocity(rng);
    ius::model::forwardKinematics(model, data, q);
    const JointMatrix mass = ius::model::computeMassMatrix(model, data);
    const JointVector gravity = ius::model::computeGravity(model, data);
    const JointVector coriolis = ius::model::computeCoriolis(model, data, qdot);

    const JointMatrix mj_mass = plant.massMatrix(q);
    const JointVector mj_gravity = plant.biasForces(q, JointVector::Zero());
    const JointVector mj_coriolis = plant.biasForces(q, qdot) - mj_gravity;

    worst_mass = std::max(worst_mass, (mj_mass - mass).cwiseAbs().maxCoeff());
    worst_gravity = std::max(worst_gravity, (mj_gravity - gravity).cwiseAbs().maxCoeff());
    worst_coriolis = std::max(worst_coriolis, (mj_coriolis - coriolis).cwiseAbs().maxCoeff());
  }
  INFO("worst |dM| " << worst_mass << " |dg| " << worst_gravity << " |dC qdot| " << worst_coriolis);
  // Same rigid bodies, two algorithms. MuJoCo's compiler re-expresses each inertia in principal
  // axes with an iterative eigensolver (~1e-7 relative), which bounds the agreement of M and C;
  // g depends on masses and CoMs only and agrees to rounding.
  CHECK(worst_mass < 1e-6);
  CHECK(worst_gravity < 1e-10);
  CHECK(worst_coriolis < 1e-6);
}

TEST_CASE("The plant carries the payloads: without them the model disagrees") {
  const auto board = ius::sim::testing::simBoard();
  const Plant plant(board);
  auto bare = board;
  bare.robot.payloads.clear();
  const ius::model::Model bare_model = ius::model::buildModel(bare);
  ius::model::Data data;
  const JointVector q = ius::sim::testing::homePosture();
  ius::model::forwardKinematics(bare_model, data, q);
  const JointVector bare_gravity = ius::model::computeGravity(bare_model, data);
  double payload_mass = 0.0;
  for (const auto& payload : board.robot.payloads) payload_mass += payload.mass_kg;
  REQUIRE(payload_mass > 0.1);
  // Joint 2 lifts the payload over a lever of tens of cm: the difference is of order m g l.
  const double difference = std::abs(plant.biasForces(q, JointVector::Zero())[1] - bare_gravity[1]);
  CHECK(difference > 0.1 * payload_mass * 9.81 * 0.1);
}

TEST_CASE("The plant's probe TCP is where our model puts it") {
  const auto board = ius::sim::testing::simBoard();
  Plant plant(board);
  const ius::model::Model model = ius::model::buildModel(board);
  ius::model::Data data;
  const auto tcp = ius::model::frameIndex(model, "probe_tcp");
  REQUIRE(tcp >= 0);
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = randomConfiguration(board, rng);
    plant.reset(q);
    ius::model::forwardKinematics(model, data, q);
    const ius::model::Transform expected = ius::model::framePose(model, data, tcp);
    CHECK((plant.state().probe_tcp.translation() - expected.translation).norm() < 1e-12);
    CHECK((plant.state().probe_tcp.linear() - expected.rotation).norm() < 1e-12);
  }
}

TEST_CASE("Free fall: at rest with zero torque the plant accelerates by -M^-1 g of our model") {
  const auto board = ius::sim::testing::simBoard();
  PlantOptions options;
  options.sensor_noise = false;
  Plant plant(board, options);
  const ius::model::Model model = ius::model::buildModel(board);
  ius::model::Data data;
  const JointVector q0 = ius::sim::testing::homePosture();
  plant.reset(q0);
  plant.setTorque(JointVector::Zero());
  plant.step(plant.timestep());
  ius::model::forwardKinematics(model, data, q0);
  const JointMatrix mass = ius::model::computeMassMatrix(model, data);
  const JointVector expected = -mass.llt().solve(ius::model::computeGravity(model, data));
  INFO("plant qddot " << plant.lastAcceleration().transpose() << "\nmodel "
                      << expected.transpose());
  CHECK((plant.lastAcceleration() - expected).norm() < 1e-6 * expected.norm());
  // And it keeps falling: after 0.2 s the shoulder has visibly moved.
  for (int k = 0; k < 200; ++k) plant.step(0.001);
  CHECK((plant.state().q_true - q0).norm() > 0.01);
}

TEST_CASE("Gravity compensation with our g(q) holds the arm still") {
  const auto board = ius::sim::testing::simBoard();
  PlantOptions options;
  options.sensor_noise = false;
  Plant plant(board, options);
  const ius::model::Model model = ius::model::buildModel(board);
  ius::model::Data data;
  const JointVector q0 = ius::sim::testing::homePosture();
  plant.reset(q0);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 2 s at 1 kHz
    ius::model::forwardKinematics(model, data, plant.state().q_true);
    plant.setTorque(ius::model::computeGravity(model, data));
    plant.step(0.001);
    worst = std::max(worst, (plant.state().q_true - q0).cwiseAbs().maxCoeff());
  }
  INFO("worst joint drift " << worst << " rad");
  CHECK(worst < 1e-6);
  // Without the compensation the same arm falls within the same time.
  plant.reset(q0);
  plant.setTorque(JointVector::Zero());
  for (int k = 0; k < 500; ++k) plant.step(0.001);
  CHECK((plant.state().q_true - q0).cwiseAbs().maxCoeff() > 0.05);
}
