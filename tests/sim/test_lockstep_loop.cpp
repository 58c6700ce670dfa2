// The lockstep loop: rate, one-cycle torque delay, brakes, traces, determinism.
#include <catch2/catch.hpp>

#include "control/model/model.hpp"
#include "control/model/model_builder.hpp"
#include "sim/lockstep/lockstep_loop.hpp"
#include "sim_test_board.hpp"

using ius::sim::JointVector;
using ius::sim::LockstepLoop;
using ius::sim::LoopCommand;
using ius::sim::LoopSample;
using ius::sim::Plant;

TEST_CASE("The loop delays each torque by one cycle and samples at the board rate") {
  const auto board = ius::sim::testing::simBoard();
  ius::sim::PlantOptions options;
  options.sensor_noise = false;
  Plant plant(board, options);
  plant.reset(ius::sim::testing::homePosture());
  std::vector<double> sample_times;
  LockstepLoop loop(plant, board.control.rate_hz, [&](const LoopSample& s, LoopCommand& c) {
    sample_times.push_back(s.time_s);
    c.tau = JointVector::Constant(0.01 * static_cast<double>(s.cycle + 1));  // tags the cycle
  });
  loop.run(5);
  const auto& trace = loop.trace();
  REQUIRE(trace.size() == 5);
  CHECK(trace[0].tau_applied == JointVector::Zero());  // nothing in flight yet
  for (std::size_t k = 1; k < trace.size(); ++k) {
    CHECK(trace[k].tau_applied == trace[k - 1].tau);  // what cycle k-1 computed
    CHECK(sample_times[k] - sample_times[k - 1] == Approx(1.0 / board.control.rate_hz));
  }
  CHECK(loop.cycle() == 5);

  Plant other(board, options);
  CHECK_THROWS_AS(LockstepLoop(other, 1500.0, [](const LoopSample&, LoopCommand&) {}),
                  std::invalid_argument);  // 0.667 ms is not a multiple of 0.5 ms
  CHECK_THROWS_AS(LockstepLoop(
                      other, 1000.0, [](const LoopSample&, LoopCommand&) {}, -1),
                  std::invalid_argument);
}

TEST_CASE("Closed on gravity compensation the loop holds the arm, braking holds it too") {
  const auto board = ius::sim::testing::simBoard();
  Plant plant(board);
  const JointVector q0 = ius::sim::testing::homePosture();
  plant.reset(q0);
  const auto model = ius::model::buildModel(board);
  ius::model::Data data;
  bool brake = false;
  LockstepLoop loop(plant, board.control.rate_hz, [&](const LoopSample& s, LoopCommand& c) {
    ius::model::forwardKinematics(model, data, s.q);  // measured, noisy
    // g(q) plus damping: the first cycle applies nothing (no torque in flight yet), so the arm
    // sags for 1 ms and the damping stops the resulting drift.
    c.tau = brake ? JointVector::Zero()
                  : JointVector(ius::model::computeGravity(model, data) - 5.0 * s.qdot);
    c.brake = brake;
  });
  loop.runFor(0.5);
  CHECK((plant.state().q_true - q0).cwiseAbs().maxCoeff() < 5e-3);  // free fall: > 0.05 rad
  // Torque off with brakes: the arm must not fall.
  brake = true;
  loop.runFor(0.5);
  const JointVector braked = plant.state().q_true;
  loop.runFor(0.5);
  CHECK(plant.state().q_true == braked);
  CHECK(plant.brakesEngaged());
  CHECK(loop.trace().back().braked);
}

TEST_CASE("The loop is deterministic for a seed") {
  const auto board = ius::sim::testing::simBoard();
  auto run = [&] {
    Plant plant(board);
    plant.reset(ius::sim::testing::homePosture());
    LockstepLoop loop(plant, board.control.rate_hz, [&](const LoopSample& s, LoopCommand& c) {
      c.tau = plant.biasForces(s.q, JointVector::Zero()) - 2.0 * s.qdot;
    });
    loop.runFor(0.2);
    std::vector<double> q;
    for (const auto& row : loop.trace()) q.insert(q.end(), row.q.data(), row.q.data() + 7);
    return q;
  };
  CHECK(run() == run());
}
