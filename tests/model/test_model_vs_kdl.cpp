// The model against KDL (kdl_parser from the same URDF, payloads as fixed segments) on 1000
// random configurations, to 1e-9 relative.
#include <random>

#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"
#include "support/kdl_reference.hpp"
#include "support/random_configurations.hpp"

namespace {

using namespace ius;

constexpr int kConfigurations = 1000;
constexpr double kRelative = 1e-9;

template <typename A, typename B>
double relativeError(const A& ours, const B& reference) {
  return (ours - reference).norm() / std::max(1.0, reference.norm());
}

struct Fixture {
  board::Board board = board::loadBoard(IUS_BOARDS_DIR "/sim");
  model::Model model = model::buildModel(board);
  model::Data data;
};

}  // namespace

TEST_CASE("forward kinematics and Jacobian of every tool frame match KDL", "[model][kdl]") {
  Fixture f;
  for (const char* frame_name : {"flange", "probe_tcp", "camera", "ft_sensor"}) {
    testing::KdlReference kdl(f.board, frame_name);
    const model::FrameIndex frame = model::frameIndex(f.model, frame_name);
    REQUIRE(frame >= 0);
    std::mt19937_64 rng(42);
    double worst_position = 0, worst_rotation = 0, worst_jacobian = 0;
    for (int n = 0; n < kConfigurations; ++n) {
      const model::JointVector q = testing::randomConfiguration(f.model, rng);
      model::forwardKinematics(f.model, f.data, q);
      const model::Transform ours = model::framePose(f.model, f.data, frame);
      const model::Transform reference = kdl.pose(q);
      model::Jacobian jacobian;
      model::frameJacobian(f.model, f.data, frame, jacobian);
      worst_position =
          std::max(worst_position, relativeError(ours.translation, reference.translation));
      worst_rotation = std::max(worst_rotation, relativeError(ours.rotation, reference.rotation));
      worst_jacobian = std::max(worst_jacobian, relativeError(jacobian, kdl.jacobian(q)));
    }
    INFO("frame " << frame_name);
    CHECK(worst_position < kRelative);
    CHECK(worst_rotation < kRelative);
    CHECK(worst_jacobian < kRelative);
  }
}

TEST_CASE("gravity, mass matrix and Coriolis torque match KDL", "[model][kdl]") {
  Fixture f;
  testing::KdlReference kdl(f.board, "probe_tcp");
  std::mt19937_64 rng(7);
  double worst_gravity = 0, worst_mass = 0, worst_coriolis = 0;
  for (int n = 0; n < kConfigurations; ++n) {
    const model::JointVector q = testing::randomConfiguration(f.model, rng);
    const model::JointVector qdot = testing::randomVelocity(f.model, rng);
    model::forwardKinematics(f.model, f.data, q);
    worst_gravity = std::max(worst_gravity,
                             relativeError(model::computeGravity(f.model, f.data), kdl.gravity(q)));
    worst_mass =
        std::max(worst_mass, relativeError(model::computeMassMatrix(f.model, f.data), kdl.mass(q)));
    worst_coriolis = std::max(
        worst_coriolis,
        relativeError(model::computeCoriolis(f.model, f.data, qdot), kdl.coriolis(q, qdot)));
  }
  CHECK(worst_gravity < kRelative);
  CHECK(worst_mass < kRelative);
  CHECK(worst_coriolis < kRelative);
}
