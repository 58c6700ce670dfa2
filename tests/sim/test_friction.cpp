// The Gaz friction model, alone and as the plant applies it.
#include <cmath>

#include <catch2/catch.hpp>

#include "control/model/joint_friction.hpp"
#include "control/model/model.hpp"
#include "control/model/model_builder.hpp"
#include "sim/plant/plant.hpp"
#include "sim_test_board.hpp"

using ius::sim::JointVector;

TEST_CASE("Gaz friction: zero at rest, sigmoid slope and saturation as the formula says") {
  const auto board = ius::sim::testing::simBoard();
  const auto& f = board.plant->friction;
  CHECK(ius::model::gazFrictionTorque(f, JointVector::Zero()).cwiseAbs().maxCoeff() < 1e-15);

  // Far from rest the sigmoid saturates at phi1 - offset (forward) and -offset (backward).
  const JointVector fast = ius::model::gazFrictionTorque(f, JointVector::Constant(50.0));
  const JointVector back = ius::model::gazFrictionTorque(f, JointVector::Constant(-50.0));
  for (int i = 0; i < 7; ++i) {
    const double offset = f.phi1[i] / (1.0 + std::exp(-f.phi2[i] * f.phi3[i]));
    CHECK(fast[i] == Approx(f.phi1[i] - offset).epsilon(1e-9));
    CHECK(back[i] == Approx(-offset).epsilon(1e-9).margin(1e-12));
  }
  // Slope at rest (viscous-like near zero) against a central finite difference.
  const double h = 1e-6;
  const JointVector slope = (ius::model::gazFrictionTorque(f, JointVector::Constant(h)) -
                             ius::model::gazFrictionTorque(f, JointVector::Constant(-h))) /
                            (2 * h);
  for (int i = 0; i < 7; ++i) {
    const double e = std::exp(-f.phi2[i] * f.phi3[i]);
    const double expected = f.phi1[i] * f.phi2[i] * e / ((1 + e) * (1 + e));
    CHECK(slope[i] == Approx(expected).epsilon(1e-6));
    CHECK(slope[i] > 0.0);  // friction always opposes motion locally
  }
}

TEST_CASE("The plant decelerates a spinning joint by the friction torque") {
  const auto board = ius::sim::testing::simBoard();
  ius::sim::PlantOptions options;
  options.sensor_noise = false;
  options.gravity = Eigen::Vector3d::Zero();
  ius::sim::Plant plant(board, options);
  ius::sim::PlantOptions frictionless = options;
  frictionless.joint_friction = false;
  ius::sim::Plant reference(board, frictionless);

  const JointVector q0 = ius::sim::testing::homePosture();
  JointVector qdot0 = JointVector::Zero();
  qdot0[6] = 1.0;
  qdot0[3] = -0.5;
  plant.reset(q0, qdot0);
  reference.reset(q0, qdot0);
  plant.setTorque(JointVector::Zero());
  reference.setTorque(JointVector::Zero());
  plant.step(plant.timestep());
  reference.step(reference.timestep());

  // M (qddot - qddot_frictionless) = -tau_f(qdot0), with M from our model.
  const auto model = ius::model::buildModel(board);
  ius::model::Data data;
  ius::model::forwardKinematics(model, data, q0);
  const auto mass = ius::model::computeMassMatrix(model, data);
  const JointVector torque = mass * (plant.lastAcceleration() - reference.lastAcceleration());
  const JointVector expected = -ius::model::gazFrictionTorque(board.plant->friction, qdot0);
  INFO("friction torque seen " << torque.transpose() << "\nexpected " << expected.transpose());
  CHECK((torque - expected).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(expected[6] < -0.1);  // the test exercises a real torque

  // Left alone, friction stops the joint: the spin decays well below its start.
  for (int k = 0; k < 2000; ++k) plant.step(0.001);
  CHECK(std::abs(plant.state().qdot_true[6]) < 0.2);
}
